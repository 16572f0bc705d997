#pragma once
// PSNR as the image benchmarks measure it: of the sRGB-encoded, clamped images (what an 8-bit
// PNG shows), over a window of the frame.
#include <algorithm>
#include <cmath>

#include "image/image.h"

namespace binsynth {

inline float srgbEncoded(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
}

// `a` is a full frame or a window-sized image, `ref` window-sized; win = {x0, y0, w, h}.
inline double windowPsnr(const ImageF& a, const ImageF& ref, const int* win) {
  const int ox = a.width == ref.width ? 0 : win[0], oy = a.width == ref.width ? 0 : win[1];
  double se = 0;
  for (int y = 0; y < ref.height; ++y)
    for (int x = 0; x < ref.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const double e = srgbEncoded(a.at(x + ox, y + oy, c)) - srgbEncoded(ref.at(x, y, c));
        se += e * e;
      }
  const double mse = se / (3.0 * ref.width * ref.height);
  return mse > 0 ? -10 * std::log10(mse) : 99;
}

}  // namespace binsynth
