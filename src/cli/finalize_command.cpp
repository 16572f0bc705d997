// binsynth finalize DATASET: the dataset-level COCO file once every scene is there (after a Slurm
// array or GNU parallel run; the last shard to finish also writes it).
#include <fmt/format.h>

#include <iostream>

#include "cli/commands.h"
#include "core/error.h"
#include "dataset/bop_dataset_writer.h"
#include "dataset/dataset_coco.h"

namespace binsynth {
namespace fs = std::filesystem;

Command addFinalizeCommand(CLI::App& app, const GlobalOptions&) {
  auto dir = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand("finalize", "Write a generated dataset's coco_annotations.json once all its scenes are complete");
  sub->add_option("dataset", *dir, "Dataset folder written by binsynth generate")->required();
  auto run = [dir]() -> int {
    const fs::path root(*dir);
    const FinalizeResult r = finalizeDatasetAt(root);
    if (!r.written) {
      std::cerr << fmt::format("binsynth: error: {}: {} of {} scenes are missing or incomplete ({}); coco_annotations.json not written\n",
                               root.string(), r.incomplete.size(), r.scenes, sceneList(r.incomplete));
      return 1;
    }
    std::cout << fmt::format("{}: {} scenes complete; wrote coco_annotations.json\n", root.string(), r.scenes);
    return 0;
  };
  return {sub, run};
}

}  // namespace binsynth
