#pragma once
// Writes the files of `binsynth render`: rgb.png, depth.exr, depth.png, normals.exr,
// normals.png, instances.png, mask/ and mask_visib/ per annotated instance, gt.json last
// (its presence marks a complete output). With a depth sensor (docs/sensors.md), depth.* hold
// the sensor's depth and depth_gt.* the exact one.
#include <filesystem>

#include <nlohmann/json.hpp>

#include "image/image.h"
#include "render/ground_truth.h"

namespace binsynth {

struct SensorOutput {
  const ImageF* depthMm = nullptr;  // the sensor's depth (0 = no return); null: the exact depth only
  nlohmann::json record;            // the model, for gt.json (null: ideal)
};

void writeRenderOutput(const std::filesystem::path& dir, const Scene& scene, const GroundTruth& gt, const ImageF& rgbLinear,
                       double depthScale, bool withAmodal, const SensorOutput& sensor = {});

}  // namespace binsynth
