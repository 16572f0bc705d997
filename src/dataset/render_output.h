#pragma once
// Writes the files of `binsynth render`: rgb.png, depth.exr, depth.png, normals.exr,
// normals.png, instances.png, mask/ and mask_visib/ per annotated instance, gt.json last
// (its presence marks a complete output). With a depth sensor (docs/sensors.md), depth.* hold
// the sensor's depth and depth_gt.* the exact one.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "image/image.h"
#include "render/ground_truth.h"

namespace binsynth {

struct SensorOutput {
  const ImageF* depthMm = nullptr;  // the sensor's depth (0 = no return); null: the exact depth only
  nlohmann::json record;            // the model, for gt.json (null: ideal)
  bool writeRgb = true;             // rgb.png / rgb.exr
  const ImageF* grayLinear = nullptr;  // a grey sensor's image: gray.png (8 or 16-bit, sRGB curve) and gray.exr (linear)
  int grayBits = 8;
  std::string sensorName;           // a rig's sensor, for gt.json ("": none)
};

void writeRenderOutput(const std::filesystem::path& dir, const Scene& scene, const GroundTruth& gt, const ImageF& rgbLinear,
                       double depthScale, bool withAmodal, const SensorOutput& sensor = {});

}  // namespace binsynth
