#pragma once
// Headlight Lambert preview from the ground-truth buffers (no extra rays): quick to look at,
// and the shading of `render --preview` and of the codebook's "phong" mode baseline.
#include "image/image.h"
#include "render/ground_truth.h"

namespace binsynth {

// Linear RGB: base colour * (ambient + (1 - ambient) * |n . v|); background black.
ImageF shadePreview(const Scene& scene, const GroundTruth& gt, float ambient = 0.1f);

}  // namespace binsynth
