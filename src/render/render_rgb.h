#pragma once
// The RGB image a dataset or `binsynth render` writes: the path tracer, then, when
// settings.denoise is on, the denoiser guided by the tracer's features and the exact instance
// ids of the ground-truth pass.
#include "render/ground_truth.h"
#include "render/path_tracer.h"

namespace binsynth {

ImageF renderRgb(const EmbreeScene& es, const LightSet& lights, const TextureCache& textures, const PathTracerSettings& settings,
                 const GroundTruth& gt, PathTracerStats* stats = nullptr);

}  // namespace binsynth
