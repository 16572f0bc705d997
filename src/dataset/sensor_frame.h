#pragma once
// One rendered view of a scene, in memory and owning its data: the camera it was traced from,
// the exact ground truth, the images as a dataset writes them and the derived labels. What the
// scene producer yields and what writers (and the Python API) consume.
#include <nlohmann/json.hpp>

#include "dataset/view_labels.h"
#include "image/image.h"
#include "render/ground_truth.h"
#include "scene/camera.h"

namespace binsynth {

struct SensorFrame {
  int scene = 0, view = 0;
  int sensor = 0;        // index into the config's rig (0 without a rig)
  PinholeCamera camera;  // the sensor's camera in this view (intrinsics, worldFromCam)
  GroundTruth gt;        // exact depth, visible ids, normals, amodal masks
  ImageU8 rgb;           // 8-bit sRGB after the sensor model: what rgb/ gets (empty: no rgb modality)
  ImageU8 gray;          // 8-bit grey (1 channel, sRGB curve): what gray/ gets at gray_bits 8
  ImageU16 gray16;       // the same at gray_bits 16
  ImageF depth;          // mm, 0 = no depth: what depth/ gets (the sensor's, or the exact depth; empty: no depth modality)
  ViewLabels labels;     // under the dataset's visibility rule and depth scale
  nlohmann::json pick;   // this image's scene_pick entry (null: pick labels off)
  double groundTruthSeconds = 0, renderSeconds = 0, sensorSeconds = 0, labelSeconds = 0, pickSeconds = 0;
};

}  // namespace binsynth
