#include "dataset/bop_layout.h"

#include <algorithm>

namespace binsynth {
namespace fs = std::filesystem;

std::vector<std::string> BopLayout::folders() const {
  std::vector<std::string> out;
  for (const char* k : {"rgb", "gray", "depth", "depth_gt", "mask", "mask_visib"}) out.push_back(folder(k));
  return out;
}

std::vector<std::string> BopLayout::sceneJsonFiles() const {
  return {sceneFile("scene_camera"), sceneFile("scene_gt"), sceneFile("scene_gt_info"), sceneFile("scene_gt_coco")};
}

bool BopLayout::complete(const fs::path& dir) const {
  std::error_code ec;
  for (const std::string& f : sceneJsonFiles())
    if (!fs::is_regular_file(dir / f, ec)) return false;
  return true;
}

bool sceneComplete(const fs::path& dir, const std::vector<BopLayout>& layouts) {
  for (const BopLayout& l : layouts)
    if (!l.complete(dir)) return false;
  return !layouts.empty();
}

std::vector<BopLayout> datasetLayouts(const nlohmann::json& record) {
  std::vector<BopLayout> out;
  if (record.is_object() && record.contains("sensors") && record["sensors"].is_array())
    for (const auto& s : record["sensors"])
      if (s.is_object() && s.contains("name") && s["name"].is_string()) out.push_back({s["name"].get<std::string>()});
  if (out.empty()) out.push_back({""});
  return out;
}

std::vector<BopLayout> sceneLayouts(const fs::path& dir) {
  std::vector<BopLayout> out;
  std::error_code ec;
  if (fs::is_regular_file(dir / "scene_gt.json", ec)) out.push_back({""});
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    const std::string pre = "scene_gt_", post = ".json";
    if (n.size() <= pre.size() + post.size() || n.compare(0, pre.size(), pre) != 0 || n.compare(n.size() - post.size(), post.size(), post) != 0) continue;
    const std::string s = n.substr(pre.size(), n.size() - pre.size() - post.size());
    // scene_gt_info.json / scene_gt_coco.json (classic) and scene_gt_info_{s}.json / scene_gt_coco_{s}.json are not scene_gt files.
    if (s == "info" || s == "coco" || s.rfind("info_", 0) == 0 || s.rfind("coco_", 0) == 0) continue;
    names.push_back(s);
  }
  std::sort(names.begin(), names.end());
  for (const std::string& s : names) out.push_back({s});
  return out;
}

}  // namespace binsynth
