#pragma once
// `binsynth report`: a static HTML page (no server, no scripts) to look at a BOP dataset, ours or
// anyone's: sampled views (RGB; visible masks with instance ids, amodal outlines, boxes; pose axes
// from scene_gt and K; colourised depth), statistics plots (instances per image, visib_fract,
// per-object counts, depth range, camera positions from above), the validator's result on a
// sample, and the settings in binsynth_dataset.json. Files that a dataset lacks are left out.
#include <filesystem>

namespace binsynth {

struct ReportOptions {
  int views = 24;         // sampled views, evenly spread over the dataset
  int validateImages = 12;  // images the validator checks fully (0 = skip the validator)
};

struct ReportStats {
  int scenes = 0, images = 0, instances = 0, sampled = 0;
  bool validated = false, valid = false;
  double seconds = 0;
};

ReportStats writeDatasetReport(const std::filesystem::path& root, const std::filesystem::path& out, const ReportOptions& options);

}  // namespace binsynth
