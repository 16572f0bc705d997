#include "dataset/dataset_coco.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/atomic_file.h"

namespace binsynth {
namespace fs = std::filesystem;
using nlohmann::json;

std::vector<int> incompleteScenes(const fs::path& split, const std::vector<int>& scenes, const std::vector<BopLayout>& layouts) {
  std::vector<int> missing;
  for (const int k : scenes)
    if (!sceneComplete(split / fmt::format("{:06d}", k), layouts)) missing.push_back(k);
  return missing;
}

std::string sceneList(const std::vector<int>& scenes) {
  std::string list;
  for (size_t i = 0; i < std::min<size_t>(scenes.size(), 5); ++i) list += fmt::format("{}{:06d}", i ? ", " : "", scenes[i]);
  if (scenes.size() > 5) list += ", ...";
  return list;
}

std::string datasetCocoText(const fs::path& root, const std::string& splitName, const std::vector<int>& scenes, const std::string& datasetName,
                            const BopLayout& layout) {
  json all = {{"info", {{"description", datasetName + (layout.sensor.empty() ? "" : ", sensor " + layout.sensor)}, {"generator", "binsynth"}}}, {"licenses", json::array()}, {"images", json::array()},
              {"annotations", json::array()}, {"categories", json::array()}};
  int globalAnn = 1;
  for (const int k : scenes) {
    const fs::path file = root / splitName / fmt::format("{:06d}", k) / layout.sceneFile("scene_gt_coco");
    std::ifstream in(file);
    if (!in) throw std::runtime_error("cannot read " + file.string());
    json sc;
    try {
      sc = json::parse(in);
    } catch (const std::exception& e) {
      throw std::runtime_error(file.string() + ": not valid JSON: " + e.what());
    }
    for (const json& c : sc["categories"]) {
      bool known = false;
      for (const json& have : all["categories"]) known = known || have["id"] == c["id"];
      if (!known) all["categories"].push_back(c);
    }
    for (json img : sc["images"]) {
      img["id"] = k * 1000 + img["id"].get<int>();
      img["file_name"] = fmt::format("{}/{:06d}/", splitName, k) + img["file_name"].get<std::string>();
      all["images"].push_back(img);
    }
    for (json a : sc["annotations"]) {
      a["image_id"] = k * 1000 + a["image_id"].get<int>();
      a["id"] = globalAnn++;
      all["annotations"].push_back(a);
    }
  }
  std::sort(all["categories"].begin(), all["categories"].end(), [](const json& a, const json& b) { return a["id"] < b["id"]; });
  return all.dump() + "\n";
}

FinalizeResult finalizeDataset(const fs::path& root, const std::string& splitName, const std::vector<int>& scenes, const std::string& datasetName,
                               const std::vector<BopLayout>& layouts) {
  FinalizeResult r;
  r.scenes = static_cast<int>(scenes.size());
  r.incomplete = incompleteScenes(root / splitName, scenes, layouts);
  if (!r.incomplete.empty()) return r;
  // Several processes may get here at once: each writes the same bytes, atomically.
  for (const BopLayout& l : layouts) writeTextFileAtomically(root / l.datasetCoco(), datasetCocoText(root, splitName, scenes, datasetName, l));
  r.written = true;
  return r;
}

}  // namespace binsynth
