#pragma once
// Every file and folder name of a BOP scene and dataset root, for one sensor. The classic
// single-sensor layout (sensor "") has rgb/, depth/, mask/, mask_visib/, scene_camera.json, ...
// and camera.json at the root; BOP's multi-sensor layout (the BOP-Industrial datasets) puts the
// sensor into every name: rgb_{s}/, gray_{s}/, depth_{s}/, mask_{s}/, mask_visib_{s}/,
// scene_camera_{s}.json, scene_gt_{s}.json, scene_gt_info_{s}.json, scene_gt_coco_{s}.json and
// camera_{s}.json. Writers, the validator, the report and finalize spell names only through here.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace binsynth {

struct BopLayout {
  std::string sensor;  // "" = the classic layout

  std::string suffix() const { return sensor.empty() ? "" : "_" + sensor; }
  // An image or mask folder of a scene: rgb, gray, depth, depth_gt, mask, mask_visib.
  std::string folder(const std::string& kind) const { return kind + suffix(); }
  // A scene file: scene_camera, scene_gt, scene_gt_info, scene_gt_coco.
  std::string sceneFile(const std::string& kind) const { return kind + suffix() + ".json"; }
  std::string rootCamera() const { return "camera" + suffix() + ".json"; }
  std::string datasetCoco() const { return "coco_annotations" + suffix() + ".json"; }
  // The sub-folders a binsynth writer may create (for stale-partial clean-up).
  std::vector<std::string> folders() const;
  // The four scene JSON files, scene_gt_coco last (the completion marker).
  std::vector<std::string> sceneJsonFiles() const;
  bool complete(const std::filesystem::path& sceneDir) const;  // its four scene files present
  // A name to show: "sensor xyz", or "" for the classic layout.
  std::string label() const { return sensor.empty() ? "" : " sensor " + sensor; }
};

// A scene written for these sensors is complete when every sensor's four files are there.
bool sceneComplete(const std::filesystem::path& sceneDir, const std::vector<BopLayout>& layouts);
// The layouts a binsynth_dataset.json names ("sensors"); the classic one when it names none.
std::vector<BopLayout> datasetLayouts(const nlohmann::json& record);
// The layouts a scene folder holds, by its scene_gt*.json files: the classic one first, then the
// sensors by name. Empty: no scene_gt file.
std::vector<BopLayout> sceneLayouts(const std::filesystem::path& sceneDir);

}  // namespace binsynth
