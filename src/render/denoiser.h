#pragma once
// A denoiser guided by the renderer's own noise-free buffers: an edge-avoiding a-trous wavelet
// filter (Dammertz et al. 2010) with variance-guided colour weights (Schied et al. 2017,
// "spatiotemporal variance-guided filtering", its spatial part). The image is divided by the
// first-hit albedo, so texture and part colour are not blurred, filtered, and multiplied back.
// Weights between two pixels:
//   - zero across instances (the exact ids of the ground-truth pass): RGB edges stay where the
//     masks are;
//   - normals: (n_p . n_q)^normalPower; depth: exp(-|z_p - z_q| / (depthSigma |grad z| |p - q|));
//   - albedo: exp(-|a_p - a_q|^2 / albedoSigma^2);
//   - colour: exp(-|l_p - l_q| / (colorSigma sqrt(var l_p))), var from the samples themselves.
// Pixels are independent within a pass: the result is the same on any thread count.
#include <cstdint>
#include <vector>

#include "image/image.h"
#include "render/pixel_features.h"

namespace binsynth {

struct DenoiseSettings {
  bool enabled = false;
  // Chosen on the bench_vs_cycles pile (scripts/bench_vs_cycles --tune, docs/rendering.md).
  int passes = 3;            // steps 1, 2, 4, ... px: a footprint of 2 (2^passes - 1) px
  double colorSigma = 2.5;
  double normalPower = 256.0;
  double depthSigma = 1.0;
  double albedoSigma = 0.1;
  // Pixels at an instance edge (an id in their 3x3 neighbourhood differs from their own) take
  // edgeSamples x spp samples: the filter pools nothing across an edge, so the part of a pixel's
  // footprint on the neighbouring instance is estimated from that pixel's own samples alone.
  // The path tracer does this when it is given the ids (PixelFeatures::layerIds).
  int edgeSamples = 8;
};

// `instance`: visible instance id per pixel (-1 = none), same size, or empty (no id guide).
ImageF denoiseImage(const ImageF& color, const PixelFeatures& features, const std::vector<int32_t>& instance, const DenoiseSettings& s);

}  // namespace binsynth
