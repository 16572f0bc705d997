#pragma once
// Image comparison for golden tests and for noise measurements.
#include "image/image.h"

namespace binsynth {

struct DiffStats {
  double psnr = 0;          // dB against `peak`; +inf for identical images
  double meanAbs = 0;       // mean absolute error over all channels
  double maxAbs = 0;        // largest absolute channel error
  double fractionOver = 0;  // share of pixels whose largest channel error exceeds the threshold
  int64_t pixels = 0;
};

// a and b must have the same size and channel count (throws std::invalid_argument otherwise).
// heatmap (optional): RGB 8-bit, black = equal, through red and yellow to white at `heatScale`.
DiffStats diffImages(const ImageF& a, const ImageF& b, double threshold, double peak, ImageU8* heatmap, double heatScale);

}  // namespace binsynth
