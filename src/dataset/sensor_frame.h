#pragma once
// One rendered view of a scene, in memory and owning its data: the camera it was traced from,
// the exact ground truth, the images as a dataset writes them and the derived labels. What the
// scene producer yields and what writers (and the Python API) consume.
#include "dataset/view_labels.h"
#include "image/image.h"
#include "render/ground_truth.h"
#include "scene/camera.h"

namespace binsynth {

struct SensorFrame {
  int scene = 0, view = 0;
  PinholeCamera camera;  // the view's camera (intrinsics, worldFromCam)
  GroundTruth gt;        // exact depth, visible ids, normals, amodal masks
  ImageU8 rgb;           // 8-bit sRGB after the sensor model: what rgb/ gets
  ImageF depth;          // mm, 0 = no depth: what depth/ gets (the sensor's, or the exact depth)
  ViewLabels labels;     // under the dataset's visibility rule and depth scale
  double groundTruthSeconds = 0, renderSeconds = 0, sensorSeconds = 0, labelSeconds = 0;
};

}  // namespace binsynth
