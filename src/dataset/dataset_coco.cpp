#include "dataset/dataset_coco.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/atomic_file.h"
#include "dataset/bop_scene_writer.h"

namespace binsynth {
namespace fs = std::filesystem;
using nlohmann::json;

std::vector<int> incompleteScenes(const fs::path& split, const std::vector<int>& scenes) {
  std::vector<int> missing;
  for (const int k : scenes)
    if (!BopSceneWriter::complete(split / fmt::format("{:06d}", k))) missing.push_back(k);
  return missing;
}

std::string sceneList(const std::vector<int>& scenes) {
  std::string list;
  for (size_t i = 0; i < std::min<size_t>(scenes.size(), 5); ++i) list += fmt::format("{}{:06d}", i ? ", " : "", scenes[i]);
  if (scenes.size() > 5) list += ", ...";
  return list;
}

std::string datasetCocoText(const fs::path& root, const std::string& splitName, const std::vector<int>& scenes, const std::string& datasetName) {
  json all = {{"info", {{"description", datasetName}, {"generator", "binsynth"}}}, {"licenses", json::array()}, {"images", json::array()},
              {"annotations", json::array()}, {"categories", json::array()}};
  int globalAnn = 1;
  for (const int k : scenes) {
    const fs::path file = root / splitName / fmt::format("{:06d}", k) / "scene_gt_coco.json";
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

FinalizeResult finalizeDataset(const fs::path& root, const std::string& splitName, const std::vector<int>& scenes, const std::string& datasetName) {
  FinalizeResult r;
  r.scenes = static_cast<int>(scenes.size());
  r.incomplete = incompleteScenes(root / splitName, scenes);
  if (!r.incomplete.empty()) return r;
  // Several processes may get here at once: each writes the same bytes, atomically.
  writeTextFileAtomically(root / "coco_annotations.json", datasetCocoText(root, splitName, scenes, datasetName));
  r.written = true;
  return r;
}

}  // namespace binsynth
