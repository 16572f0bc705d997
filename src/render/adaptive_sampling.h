#pragma once
// Adaptive sampling with Cycles' rule: a pixel's error is |I - A|_1 / (1e-4 + sqrt(|I|_1)),
// I the mean of all its samples and A the mean of its even-numbered ones; checks run every 4
// samples from the minimum on, over the whole image at once, and a converged pixel keeps
// sampling while a pixel of its 3x3 neighbourhood has not converged (Cycles' x/y filter), so
// no lone noisy pixel is left beside a region that stopped. Decisions depend only on the
// image's own samples at the checkpoints: images stay thread-count independent.
#include <cstdint>
#include <vector>

#include "core/math.h"

namespace binsynth {

double adaptiveError(const Vec3d& sum, const Vec3d& sumEven, int samples);

// Sample counts after which the convergence check runs: every multiple of 4 from minSamples
// on (0: Cycles' default, max(4, sqrt(spp))), below spp.
std::vector<int> adaptiveCheckpoints(int spp, int minSamples);

// Pixels still to sample (1) given which have converged (1), w x h row-major: the unconverged
// pixels dilated by one pixel in x and y.
std::vector<uint8_t> pixelsToSample(const std::vector<uint8_t>& converged, int w, int h);

}  // namespace binsynth
