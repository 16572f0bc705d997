#pragma once
// Unidirectional path tracing with next-event estimation and multiple importance sampling
// (power heuristic) over the principled BSDF, Russian roulette, per-lobe bounce limits (to
// match Cycles' settings, e.g. glossy bounces 0), filter importance sampling (each pixel is
// independent: the same image for any thread count) and exposure. Output: linear RGB.
#include <cstdint>

#include "image/image.h"
#include "render/denoiser.h"
#include "render/embree_scene.h"
#include "render/light_set.h"
#include "render/pixel_features.h"
#include "render/texture.h"

namespace binsynth {

enum class PixelFilter { Box, Gaussian, BlackmanHarris };

struct PathTracerSettings {
  int spp = 64;
  int maxBounces = 8;         // surface interactions after the camera ray
  int maxDiffuseBounces = 8;  // Cycles-style per-lobe limits
  int maxGlossyBounces = 8;
  // Russian roulette from this surface hit on (0 = the camera ray's hit, 1 = the first bounce's).
  // 2 as Cycles: its bounce counter is 1 at the first bounce's hit, and it plays roulette only
  // past min_bounce + 1 = 1.
  int rouletteDepth = 2;
  PixelFilter filter = PixelFilter::BlackmanHarris;
  double filterWidth = 1.5;   // pixels (Cycles' default Blackman-Harris width)
  double exposure = 0;        // stops: the image is scaled by 2^exposure
  // Thin-lens depth of field: a lens of this diameter (mm, 0 = pinhole) focused at this depth
  // (z, mm). A point at depth z is spread over a disc of diameter f A |1/z - 1/z_focus| pixels.
  // Only the image is defocused: ground truth stays the pinhole's.
  double apertureMm = 0, focusDistanceMm = 0;
  uint64_t seed = 0;
  int firstSample = 0;        // render samples [firstSample, firstSample + spp) (progressive/reference)
  // Adaptive sampling (Cycles' rule, render/adaptive_sampling.h): a pixel stops once the means
  // of all its samples and of its even-numbered samples agree, |I - A|_1 / (1e-4 + sqrt(|I|_1))
  // < noiseThreshold, and no pixel of its 3x3 neighbourhood is still unconverged; checked over
  // the whole image every 4 samples from adaptiveMinSamples on (0 = max(4, sqrt(spp))).
  // 0 = off: spp everywhere. Thread-count independent.
  double noiseThreshold = 0;
  int adaptiveMinSamples = 0;
  // Optional window of the image (pixels [x0, x0 + w) x [y0, y0 + h)); w = 0: the whole image.
  // Pixels are the same as in a full render: a window is a crop, not a different camera.
  int windowX0 = 0, windowY0 = 0, windowW = 0, windowH = 0;
  // Applied by the callers that write images (render, generate) after tracing, guided by the
  // tracer's features and the ground truth's instance ids (render/denoiser.h).
  DenoiseSettings denoise;
};

struct PathTracerStats {
  int64_t rays = 0;  // every ray cast: camera, continuation and shadow rays
  int64_t samples = 0;  // camera samples taken (spp x pixels without adaptive sampling)
  double seconds = 0;
};

// `features` (optional): first-hit albedo, normal, depth and the luminance variance per pixel.
ImageF renderPathTraced(const EmbreeScene& es, const LightSet& lights, const TextureCache& textures, const PathTracerSettings& settings,
                        PathTracerStats* stats = nullptr, PixelFeatures* features = nullptr);

const char* pixelFilterName(PixelFilter f);

}  // namespace binsynth
