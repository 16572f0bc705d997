#include "render/adaptive_sampling.h"

#include <algorithm>
#include <cmath>

namespace binsynth {

double adaptiveError(const Vec3d& sum, const Vec3d& sumEven, int samples) {
  const Vec3d I = sum / samples, A = sumEven * (2.0 / samples);
  return (I - A).cwiseAbs().sum() / (1e-4 + std::sqrt(std::max(0.0, I.sum())));
}

std::vector<int> adaptiveCheckpoints(int spp, int minSamples) {
  if (minSamples <= 0) minSamples = std::max(4, static_cast<int>(std::lround(std::sqrt(double(spp)))));
  std::vector<int> checks;
  for (int n = std::max(4, (minSamples + 3) / 4 * 4); n < spp; n += 4) checks.push_back(n);
  return checks;
}

std::vector<uint8_t> pixelsToSample(const std::vector<uint8_t>& converged, int w, int h) {
  std::vector<uint8_t> active(converged.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (converged[size_t(y) * w + x]) continue;
      for (int yy = std::max(0, y - 1); yy <= std::min(h - 1, y + 1); ++yy)
        for (int xx = std::max(0, x - 1); xx <= std::min(w - 1, x + 1); ++xx) active[size_t(yy) * w + xx] = 1;
    }
  return active;
}

}  // namespace binsynth
