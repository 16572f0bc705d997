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
//   - colour: exp(-|l_p - l_q| / (sigma_p sqrt(var l_p))), var from the samples themselves and
//     sigma_p wider where var rests on few samples (DenoiseSettings::colorSigmaSamples).
// The first passes (DenoiseSettings::firstOrderPasses) fit a plane in the image position to the
// weighted taps instead of taking their weighted mean (a first-order, local linear regression):
// where the weights keep only one side of the kernel (beside an instance edge, a crease, a
// contact shadow's own gradient), a weighted mean of a shading gradient is biased towards that
// side, a plane is not.
// Pixels are independent within a pass: the result is the same on any thread count.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "image/image.h"
#include "render/pixel_features.h"

namespace binsynth {

struct DenoiseSettings {
  bool enabled = false;
  // Chosen on the bench_vs_cycles pile (scripts/bench_vs_cycles --tune, docs/rendering-measurements.md).
  int passes = 3;            // steps 1, 2, 4, ... px: a footprint of 2 (2^passes - 1) px
  // The colour weight's sigma of a pixel whose variance comes from n own-layer samples
  // (PixelFeatures::ownSamples) is colorSigma (1 + m / n): twice colorSigma at n = m, with
  // m = max(colorSigmaSamples, colorSigmaSamplesPerSpp x the image's spp (PixelFeatures::spp)).
  // A path tracer's luminance samples are skewed (mostly dim, a few bright), so the sample
  // variance of a few of them is below the true variance in most pixels and a fixed sigma would
  // keep those pixels from pooling: the blotches of low sample counts. Pixels with many samples
  // (the extra round's) get a tighter weight. The best m grew with spp (16 at 3-8 spp, about
  // 2 spp at 16-64 spp, on every benchmark scene; docs/rendering-measurements.md). Without ownSamples the
  // sigma is colorSigma.
  double colorSigma = 1.3;
  double colorSigmaSamples = 16;
  double colorSigmaSamplesPerSpp = 2;
  double normalPower = 256.0;
  double depthSigma = 1.0;
  double albedoSigma = 0.1;
  // Passes that fit a plane (above); later passes take the weighted mean. 2 of the 3 passes
  // scored best on the bin_picking_300 views and the cup and plate piles under a constant sky
  // (+0.8 to +1.9 dB at 16 spp); 1 did 0.1-0.6 dB better on the HDR-lit and metal piles
  // (docs/rendering-measurements.md). A pixel keeps the mean where the plane's variance would exceed
  // firstOrderMaxInflation x the mean's.
  int firstOrderPasses = 2;
  double firstOrderMaxInflation = 4;
  // Pixels the filter pools little take edgeSamples x spp samples, in a last round:
  //  - instance edges (an id in their 3x3 neighbourhood differs from their own; with
  //    PixelFeatures::layerIds): the part of their footprint on the neighbouring instance is
  //    estimated from their own samples alone;
  //  - pixels whose poolingShare, on the features of the first spp samples, is below poolShare
  //    (thin rims and small faces, above all diagonal ones; hole walls; pixels whose samples
  //    straddle a crease). 0: instance edges only;
  //  - texture edges: pixels whose own samples' first-hit albedos spread more than albedoEdge
  //    (their standard deviation, as |a| of the 3 channels; 0: off). The albedo multiplied back
  //    is the pixel's own mean, so its coverage noise at a texture edge is the filter's output
  //    error there.
  int edgeSamples = 8;
  double poolShare = 0.3;
  double albedoEdge = 0.05;
};

// m of the colour weight (above) for an image of `spp` samples per pixel.
inline double colorSigmaSampleCount(const DenoiseSettings& s, int spp) { return std::max(s.colorSigmaSamples, s.colorSigmaSamplesPerSpp * spp); }

// Per pixel, the share of a flat region's weight that the guide weights (ids, normals, depth,
// albedo; not the colour) of the first two passes give its neighbourhood, averaged over the two:
// 1 inside a flat region, 11/16 beside a straight instance edge, lower where the filter can pool
// little. Read by the path tracer to choose the pixels that take edgeSamples.
std::vector<float> poolingShare(const PixelFeatures& features, const std::vector<int32_t>& instance, const DenoiseSettings& s);

// `instance`: visible instance id per pixel (-1 = none), same size, or empty (no id guide).
ImageF denoiseImage(const ImageF& color, const PixelFeatures& features, const std::vector<int32_t>& instance, const DenoiseSettings& s);

}  // namespace binsynth
