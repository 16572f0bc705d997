#pragma once
// Each subcommand registers its options on the CLI11 app and returns the function that runs it.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace binsynth {

struct GlobalOptions {
  int threads = 0;  // 0 = all cores
  uint64_t seed = 0;
  bool seedGiven = false;
};

struct Command {
  CLI::App* app = nullptr;       // the subcommand
  std::function<int()> run;      // runs it after parsing; returns the exit code
};

// For --out: an empty path would write into the current folder.
inline CLI::Validator nonEmptyPath() {
  return CLI::Validator([](std::string& s) { return s.empty() ? std::string("must not be empty") : std::string(); }, "PATH");
}

// A number in [lo, hi]; unlike CLI::Range it refuses NaN (which compares false with both ends).
inline CLI::Validator finiteRange(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) {
        double v = 0;
        try {
          size_t used = 0;
          v = std::stod(s, &used);
          if (used != s.size()) return std::string("must be a number");
        } catch (const std::exception&) {
          return std::string("must be a number");
        }
        return v >= lo && v <= hi ? std::string() : fmt::format("must be a number in [{}, {}], got {}", lo, hi, s);
      },
      fmt::format("[{}, {}]", lo, hi));
}

// --shard i/N (e.g. $SLURM_ARRAY_TASK_ID/N) -> (i, N); an InputError naming the option otherwise.
void parseShard(const std::string& text, int& index, int& count);

// The obj_ids of a BOP models folder's models_info.json, sorted (--models); an InputError naming
// the file when it is missing, not JSON or empty.
std::vector<int> bopModelIds(const std::filesystem::path& modelsDir);


Command addRenderCommand(CLI::App& app, const GlobalOptions& global);
Command addDiffCommand(CLI::App& app, const GlobalOptions& global);
Command addDropCommand(CLI::App& app, const GlobalOptions& global);
Command addCodebookCommand(CLI::App& app, const GlobalOptions& global);
Command addAaeTrainCommand(CLI::App& app, const GlobalOptions& global);
Command addNaiveCommand(CLI::App& app, const GlobalOptions& global);
Command addReportCommand(CLI::App& app, const GlobalOptions& global);
Command addGenerateCommand(CLI::App& app, const GlobalOptions& global);
Command addValidateCommand(CLI::App& app, const GlobalOptions& global);
Command addFinalizeCommand(CLI::App& app, const GlobalOptions& global);
Command addScoreCommand(CLI::App& app, const GlobalOptions& global);

}  // namespace binsynth
