#pragma once
// Checks a BOP dataset folder (binsynth's or anyone's): files and keys, types, rotations,
// ids across files, masks against scene_gt_info, and geometry (model vertices projected with
// K, R, t inside bbox_obj; the posed model's silhouette and depth, re-rendered with Embree,
// against mask/ and depth/).
#include <filesystem>
#include <string>
#include <vector>

namespace binsynth {

struct ValidationReport {
  std::vector<std::string> problems;
  int scenes = 0, images = 0, instances = 0;
  bool ok() const { return problems.empty(); }
};

// A folder that is not a BOP root (a dataset's parent, its models/, anything else) gives one
// problem saying so and what a root holds.
ValidationReport validateBopDataset(const std::filesystem::path& root, size_t maxProblems = 50);

}  // namespace binsynth
