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
  int imagesChecked = 0;  // images that got the file, mask and geometry checks
  int pilesChecked = 0;   // binsynth scenes whose render-mesh overlaps were re-measured
  bool ok() const { return problems.empty(); }
};

// A folder that is not a BOP root (a dataset's parent, its models/, anything else) gives one
// problem saying so and what a root holds.
// Strides > 1: every image's JSON entries are checked, but only every imageStride-th image
// (counted over the whole dataset) gets the file, mask and geometry checks, and only every
// sceneStride-th scene the pile check (reports use it to stay quick; `validate` checks all).
ValidationReport validateBopDataset(const std::filesystem::path& root, size_t maxProblems = 50, int imageStride = 1, int sceneStride = 1);

}  // namespace binsynth
