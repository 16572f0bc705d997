#pragma once
// What the path tracer records of each pixel's first hits besides the colour, for the denoiser.
// A pixel's samples spread over its filter's footprint (1.5 px): at an instance edge some of
// them hit the neighbour. With layerIds (the instance each pixel centre sees, from the ground
// truth), a pixel's samples split into its own layer (first hit = that instance) and the rest:
// the features, the variance and ownShare describe the own layer only, and `other` holds the
// rest's colour. colour = ownShare x (own layer's mean) + other. The denoiser filters the own
// layer, whose features are those of one surface, and adds `other` back unfiltered.
#include <cstdint>
#include <vector>

#include "image/image.h"

namespace binsynth {

struct PixelFeatures {
  std::vector<int32_t> layerIds;  // input, optional: instance per pixel (-1 = none), row-major

  ImageF albedo;    // 3 channels: base colour at the first hit (1 where the ray escaped)
  ImageF normal;    // 3 channels: world-space shading normal (0 where the ray escaped)
  ImageF depth;     // 1 channel: distance to the first hit, mm (0 where the ray escaped)
  ImageF variance;  // 1 channel: variance of the own layer's mean luminance (with exposure)
  ImageF other;     // 3 channels: sum of the other samples' colour / all samples (with exposure)
  ImageF ownShare;  // 1 channel: own-layer samples / all samples (1 without layerIds)
  ImageF ownSamples;  // 1 channel: the number of own-layer samples (the variance's sample count)
  int spp = 0;        // the image's samples per pixel (PathTracerSettings::spp; 0 = not known)
};

}  // namespace binsynth
