#pragma once
// One sensor's files in a BOP scene folder (train_pbr/{scene:06d}/): per view rgb, gray, depth,
// mask, mask_visib, and the scene's JSON files (scene_camera, scene_gt, scene_gt_info,
// scene_gt_coco), named by the sensor's BopLayout. Images are written as views arrive; the JSON
// files only by finish(), scene_gt_coco the very last, so a folder with all four JSON files of
// every sensor is a complete scene (what resuming relies on). A rig's writers call
// writeAnnotations() each, then writeCompletionMarker() each, so that no sensor's marker comes
// before another sensor's annotations.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dataset/bop_layout.h"
#include "dataset/sensor_frame.h"
#include "dataset/view_labels.h"
#include "dataset/visibility.h"
#include "image/image.h"
#include "render/ground_truth.h"
#include "scene/scene.h"

namespace binsynth {

struct BopWriteOptions {
  BopLayout layout;               // the sensor's names ("": the classic layout)
  bool writeRgb = true, writeGray = false, writeDepth = true;  // the sensor's modalities
  std::string rgbFormat = "jpg";  // jpg (BOP PBR splits) or png
  std::string grayFormat = "png";  // png or tif
  std::string depthFormat = "png";  // png or tif (16-bit)
  int jpegQuality = 95;
  double depthScale = 0.1;        // mm per depth PNG unit
  VisibilityRule visibility;
  std::string datasetName = "binsynth";
  // COCO categories (obj_id, name) of every part type, listed in each scene file whether or not
  // the scene shows them; empty: the obj_ids seen, named by their number.
  std::vector<std::pair<int, std::string>> categories;
  bool cleanDepthFolder = false;  // also depth_gt/: the exact depth beside a sensor's (output.depth: both)
};

// The images of one view as written: each null when the sensor lacks the modality (depthMm
// null with writeDepth: the ground truth's depth).
struct ViewImages {
  const ImageU8* rgb = nullptr;     // 8-bit sRGB, 3 channels
  const ImageU8* gray = nullptr;    // 8-bit, 1 channel
  const ImageU16* gray16 = nullptr; // 16-bit, 1 channel
  const ImageF* depthMm = nullptr;  // mm, 0 = no depth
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
  void addView(int imId, const PinholeCamera& camera, const GroundTruth& gt, const ViewLabels& labels, const ViewImages& images);
  // A frame of this scene and sensor (frame.view is the image id).
  void addFrame(const SensorFrame& frame);
  // A further JSON file of the scene (binsynth's own records, e.g. scene_physics.json), written
  // by finish() before the file that marks the scene complete. BOP readers ignore it.
  void addSceneFile(const std::string& name, nlohmann::json content);
  void finish() {
    writeAnnotations();
    writeCompletionMarker();
  }
  void writeAnnotations();       // the further files, scene_camera, scene_gt, scene_gt_info
  void writeCompletionMarker();  // scene_gt_coco

  static bool complete(const std::filesystem::path& dir);  // the classic layout's four JSON files present

 private:
  std::filesystem::path dir_;
  int sceneIndex_;
  BopWriteOptions opts_;
  nlohmann::json camera_, gt_, gtInfo_, coco_, pick_;
  int nextAnnotationId_ = 1;
  std::vector<std::pair<std::string, nlohmann::json>> extraFiles_;
};

}  // namespace binsynth
