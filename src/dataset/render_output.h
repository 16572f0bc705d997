#pragma once
// Writes the files of `binsynth render`: rgb.png, depth.exr, depth.png, normals.exr,
// normals.png, instances.png, mask/ and mask_visib/ per annotated instance, gt.json last
// (its presence marks a complete output).
#include <filesystem>

#include "image/image.h"
#include "render/ground_truth.h"

namespace binsynth {

void writeRenderOutput(const std::filesystem::path& dir, const Scene& scene, const GroundTruth& gt, const ImageF& rgbLinear,
                       double depthScale, bool withAmodal);

}  // namespace binsynth
