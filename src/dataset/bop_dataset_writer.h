#pragma once
// A BOP dataset folder that several jobs and processes write into: the root files (camera.json,
// models/, models_info.json, binsynth_dataset.json), the scene claims and the dataset-level COCO.
//
// binsynth_dataset.json holds the dataset-wide settings and one record per job (the scenes
// [first_scene, first_scene + scenes) it makes, its views, seed, render settings, the config as
// written, its meshes' content hashes and a hash over all of it). Re-running a job resumes only
// when its record is identical; a changed config is refused naming what changed, unless
// `overwrite`, which removes that job's scenes first. Jobs with other first_scene ranges (and
// other part types) merge into one dataset: models_info.json is the union of their entries.
// All of it is checked, under the folder's lock, before anything is written.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/file_lock.h"
#include "dataset/bop_layout.h"
#include "dataset/dataset_coco.h"

namespace binsynth {

struct DatasetModelFile {
  int objId = 0;
  std::string ply;             // models/obj_XXXXXX.ply
  nlohmann::json info;         // its models_info.json entry
  std::string textureName;     // models/obj_XXXXXX.EXT beside it (the PLY's TextureFile), or empty
  std::string textureBytes;    // its content
};

struct DatasetJobContent {
  // camera.json, or camera_{sensor}.json per sensor of a rig: (file name, content)
  std::vector<std::pair<std::string, std::string>> cameraFiles;
  std::vector<DatasetModelFile> models;
  nlohmann::json datasetFields;           // the same for every job (name, split, depth_scale, mask rule)
  nlohmann::json job;                     // this job's record: first_scene, scenes, views, config_hash, ...
};

class BopDatasetWriter {
 public:
  // Checks and writes the root files for `content` (see above); throws InputError on a conflict.
  BopDatasetWriter(std::filesystem::path root, const DatasetJobContent& content, bool overwrite);

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path sceneDir(int scene) const;
  // The scene's lock, or nullopt when another live process holds it.
  std::optional<FileLock> claimScene(int scene) const;
  // coco_annotations.json (per sensor of a rig: coco_annotations_{sensor}.json) over every job's
  // scenes once all are complete.
  FinalizeResult finalize() const;
  // The sensors' layouts of this dataset (the classic one without a rig).
  const std::vector<BopLayout>& layouts() const { return layouts_; }
  bool sceneComplete(int scene) const { return binsynth::sceneComplete(sceneDir(scene), layouts_); }

 private:
  std::filesystem::path root_, split_;
  std::vector<BopLayout> layouts_;
};

// The scene ids a binsynth_dataset.json covers (every job's range, sorted), and the views each
// should hold; older single-job records give 0..scenes-1.
std::vector<std::pair<int, int>> datasetScenesAndViews(const nlohmann::json& record);
// Writes coco_annotations.json for the dataset at `root` from its binsynth_dataset.json.
FinalizeResult finalizeDatasetAt(const std::filesystem::path& root);

// "render.spp 16 -> 24, seed 5 -> 6": the leaves that differ between two JSON trees (up to 6).
std::string jsonDifferences(const nlohmann::json& before, const nlohmann::json& after);

}  // namespace binsynth
