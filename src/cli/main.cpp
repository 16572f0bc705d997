// binsynth: synthetic bin-picking datasets for 6D pose estimation.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>

#include <iostream>
#include <vector>
#include <memory>
#include <thread>

#include "cli/commands.h"
#include "core/error.h"
#include "core/heap_reuse.h"

int main(int argc, char** argv) {
  using namespace binsynth;
  keepFreedHeapForReuse();
  CLI::App app{"binsynth: synthetic bin-picking datasets for 6D object pose estimation"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("binsynth ") + BINSYNTH_VERSION);
  GlobalOptions global;
  std::string logLevel = "info";
  std::string seedText;
  // The global options, accepted before the subcommand and after it (where people type them),
  // and listed in every --help.
  auto addGlobalOptions = [&](CLI::App& a) {
    a.add_option("--threads", global.threads, "Worker threads (0 = all cores); results are identical for any value")
        ->check(CLI::Range(0, 1024))
        ->group("Global options");
    // Read as text and range-checked below: CLI11 would wrap -1 and saturate 2^64 into a uint64.
    a.add_option("--seed", seedText, "Job seed, an integer in [0, 2^63 - 1] (overrides the config's seed)")->group("Global options");
    a.add_option("--log-level", logLevel, "trace, debug, info, warn, error, off")
        ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
        ->group("Global options");
  };
  addGlobalOptions(app);

  const std::vector<Command> commands = {addRenderCommand(app, global), addDiffCommand(app, global), addDropCommand(app, global), addCodebookCommand(app, global), addAaeTrainCommand(app, global), addNaiveCommand(app, global), addGenerateCommand(app, global), addValidateCommand(app, global), addReportCommand(app, global), addFinalizeCommand(app, global), addScoreCommand(app, global)};
  for (const Command& c : commands) addGlobalOptions(*c.app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::Success& e) {  // --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "binsynth: error: " << e.what() << " (see binsynth --help)\n";
    return 2;
  }
  global.seedGiven = app.count("--seed") > 0;
  for (const Command& c : commands) global.seedGiven = global.seedGiven || c.app->count("--seed") > 0;
  if (global.seedGiven) {
    const bool digits = !seedText.empty() && seedText.size() <= 19 && seedText.find_first_not_of("0123456789") == std::string::npos;
    if (!digits || (seedText.size() == 19 && seedText > "9223372036854775807")) {
      std::cerr << "binsynth: error: --seed: must be an integer in [0, 9223372036854775807], got '" << seedText << "'\n";
      return 2;
    }
    global.seed = std::stoull(seedText);
  }

  auto logger = spdlog::stderr_color_mt("binsynth");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%H:%M:%S] %^%l%$ %v");
  spdlog::set_level(spdlog::level::from_str(logLevel));

  const int threads = global.threads > 0 ? global.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  tbb::global_control limitThreads(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));

  try {
    for (const Command& c : commands)
      if (c.app->parsed()) return c.run();
  } catch (const InputError& e) {
    std::cerr << "binsynth: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "binsynth: error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
