#include "image/image_diff.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace binsynth {

DiffStats diffImages(const ImageF& a, const ImageF& b, double threshold, double peak, ImageU8* heatmap, double heatScale) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels)
    throw std::invalid_argument("images differ in size: " + std::to_string(a.width) + "x" + std::to_string(a.height) + "x" +
                                std::to_string(a.channels) + " vs " + std::to_string(b.width) + "x" + std::to_string(b.height) + "x" +
                                std::to_string(b.channels));
  DiffStats s;
  s.pixels = static_cast<int64_t>(a.width) * a.height;
  if (heatmap) *heatmap = ImageU8(a.width, a.height, 3);
  double sumSq = 0, sumAbs = 0;
  int64_t over = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      double worst = 0;
      for (int c = 0; c < a.channels; ++c) {
        const double d = std::abs(double(a.at(x, y, c)) - double(b.at(x, y, c)));
        const double dd = std::isfinite(d) ? d : std::numeric_limits<double>::max();
        sumSq += dd * dd;
        sumAbs += dd;
        worst = std::max(worst, dd);
      }
      s.maxAbs = std::max(s.maxAbs, worst);
      if (worst > threshold) ++over;
      if (heatmap) {
        const double t = std::clamp(worst / heatScale, 0.0, 1.0);
        heatmap->at(x, y, 0) = static_cast<uint8_t>(std::lround(255 * std::clamp(3 * t, 0.0, 1.0)));
        heatmap->at(x, y, 1) = static_cast<uint8_t>(std::lround(255 * std::clamp(3 * t - 1, 0.0, 1.0)));
        heatmap->at(x, y, 2) = static_cast<uint8_t>(std::lround(255 * std::clamp(3 * t - 2, 0.0, 1.0)));
      }
    }
  const double n = static_cast<double>(s.pixels) * a.channels;
  s.meanAbs = n > 0 ? sumAbs / n : 0;
  const double mse = n > 0 ? sumSq / n : 0;
  s.psnr = mse > 0 ? 10.0 * std::log10(peak * peak / mse) : std::numeric_limits<double>::infinity();
  s.fractionOver = s.pixels ? static_cast<double>(over) / s.pixels : 0;
  return s;
}

}  // namespace binsynth
