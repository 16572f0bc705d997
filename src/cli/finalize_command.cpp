// binsynth finalize DATASET: the dataset-level COCO file once every scene is there (after a Slurm
// array or GNU parallel run; the last shard to finish also writes it).
#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "core/error.h"
#include "dataset/dataset_coco.h"

namespace binsynth {
namespace fs = std::filesystem;

Command addFinalizeCommand(CLI::App& app, const GlobalOptions&) {
  auto dir = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand("finalize", "Write a generated dataset's coco_annotations.json once all its scenes are complete");
  sub->add_option("dataset", *dir, "Dataset folder written by binsynth generate")->required();
  auto run = [dir]() -> int {
    const fs::path root(*dir), meta = root / "binsynth_dataset.json";
    std::ifstream in(meta);
    if (!in) throw InputError(meta.string() + ": missing (not a folder written by binsynth generate)");
    nlohmann::json m;
    try {
      m = nlohmann::json::parse(in);
    } catch (const std::exception& e) {
      throw InputError(meta.string() + ": not valid JSON: " + e.what());
    }
    if (!m.contains("scenes") || !m["scenes"].is_number_integer() || m["scenes"].get<int>() < 1)
      throw InputError(meta.string() + ": field 'scenes' missing or not a positive integer");
    const int scenes = m["scenes"];
    const std::string split = m.value("split", "train_pbr"), name = m.value("name", "binsynth");
    const FinalizeResult r = finalizeDataset(root, split, scenes, name);
    if (!r.written) {
      std::cerr << fmt::format("binsynth: error: {}: {} of {} scenes are missing or incomplete ({}); coco_annotations.json not written\n",
                               (root / split).string(), r.incomplete.size(), scenes, sceneList(r.incomplete));
      return 1;
    }
    std::cout << fmt::format("{}: {} scenes complete; wrote coco_annotations.json\n", root.string(), scenes);
    return 0;
  };
  return {sub, run};
}

}  // namespace binsynth
