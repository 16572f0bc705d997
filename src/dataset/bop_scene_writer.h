#pragma once
// One BOP scene folder (train_pbr/{scene:06d}/): per view rgb, depth, mask, mask_visib, and the
// scene's JSON files (scene_camera, scene_gt, scene_gt_info, scene_gt_coco). Images are written
// as views arrive; the JSON files only by finish(), scene_gt_coco.json the very last, so a
// folder with all four JSON files is a complete scene (what resuming relies on).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dataset/sensor_frame.h"
#include "dataset/view_labels.h"
#include "dataset/visibility.h"
#include "image/image.h"
#include "render/ground_truth.h"
#include "scene/scene.h"

namespace binsynth {

struct BopWriteOptions {
  std::string rgbFormat = "jpg";  // jpg (BOP PBR splits) or png
  int jpegQuality = 95;
  double depthScale = 0.1;        // mm per depth PNG unit
  VisibilityRule visibility;
  std::string datasetName = "binsynth";
  // COCO categories (obj_id, name) of every part type, listed in each scene file whether or not
  // the scene shows them; empty: the obj_ids seen, named by their number.
  std::vector<std::pair<int, std::string>> categories;
  bool cleanDepthFolder = false;  // also depth_gt/: the exact depth beside a sensor's (output.depth: both)
};

class BopSceneWriter {
 public:
  BopSceneWriter(std::filesystem::path dir, int sceneIndex, const BopWriteOptions& options);
  // Writes view `imId`'s images and records its annotations. Every annotated instance of the
  // scene is listed in scene_gt, visible or not. `gt` needs amodal masks (with amodal depth
  // for the bop19 rule).
  void addView(int imId, const Scene& scene, const GroundTruth& gt, const ImageF& linearRgb);
  // The same with the image already in its 8-bit display encoding (written as it is), and
  // optionally the depth to write instead of the ground truth's (a sensor model's, mm).
  void addView(int imId, const Scene& scene, const GroundTruth& gt, const ImageU8& srgb, const ImageF* depthMm = nullptr);
  // The same for a view traced from `camera` (scene.camera is not read), optionally with its
  // labels already derived (deriveLabels with this writer's depth scale and visibility rule).
  void addView(int imId, const Scene& scene, const PinholeCamera& camera, const GroundTruth& gt, const ImageU8& srgb,
               const ImageF* depthMm = nullptr);
  void addView(int imId, const Scene& scene, const PinholeCamera& camera, const GroundTruth& gt, const ViewLabels& labels,
               const ImageU8& srgb, const ImageF* depthMm = nullptr);
  // A frame of this scene (frame.view is the image id).
  void addFrame(const Scene& scene, const SensorFrame& frame) {
    addView(frame.view, scene, frame.camera, frame.gt, frame.labels, frame.rgb, &frame.depth);
  }
  // A further JSON file of the scene (binsynth's own records, e.g. scene_physics.json), written
  // by finish() before the file that marks the scene complete. BOP readers ignore it.
  void addSceneFile(const std::string& name, nlohmann::json content);
  void finish();

  static bool complete(const std::filesystem::path& dir);  // all four JSON files present

 private:
  std::filesystem::path dir_;
  int sceneIndex_;
  BopWriteOptions opts_;
  nlohmann::json camera_, gt_, gtInfo_, coco_;
  int nextAnnotationId_ = 1;
  std::vector<std::pair<std::string, nlohmann::json>> extraFiles_;
};

}  // namespace binsynth
