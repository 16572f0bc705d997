// binsynth report DATASET --out DIR: a static HTML page to look at a BOP dataset.
#include <spdlog/spdlog.h>

#include <filesystem>

#include "cli/commands.h"
#include "core/error.h"
#include "jobs/dataset_report.h"

namespace binsynth {

Command addReportCommand(CLI::App& app, const GlobalOptions&) {
  auto dir = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto opts = std::make_shared<ReportOptions>();
  CLI::App* sub = app.add_subcommand("report", "A static HTML report of a BOP dataset: sampled views with overlays, statistics, validation");
  sub->add_option("dataset", *dir, "Dataset root (holds models/ and the split folders)")->required();
  sub->add_option("--out", *out, "Report folder (index.html, views/, plots/)")->required()->check(nonEmptyPath());
  sub->add_option("--views", opts->views, "Views to show, evenly spread over the dataset")->check(CLI::Range(1, 1000))->default_str("24");
  sub->add_option("--validate", opts->validateImages, "Images the validator checks fully (0 = skip)")->check(CLI::Range(0, 1000000))->default_str("12");
  auto run = [dir, out, opts]() -> int {
    if (!std::filesystem::is_directory(*dir)) throw InputError(*dir + ": not a folder");
    const ReportStats st = writeDatasetReport(*dir, *out, *opts);
    spdlog::info("report: {} of {} images shown, {} in {:.1f} s -> {}/index.html", st.sampled, st.images,
                 st.validated ? (st.valid ? "valid on the sample" : "PROBLEMS found") : "not validated", st.seconds, *out);
    return 0;
  };
  return {sub, run};
}

}  // namespace binsynth
