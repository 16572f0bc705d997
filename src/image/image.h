#pragma once
// A plain interleaved image buffer.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace binsynth {

template <class T>
struct Image {
  int width = 0, height = 0, channels = 1;
  std::vector<T> pixels;  // row-major, interleaved channels

  Image() = default;
  Image(int w, int h, int c, T fill = T()) : width(w), height(h), channels(c), pixels(static_cast<size_t>(w) * h * c, fill) {}
  T& at(int x, int y, int c = 0) { return pixels[(static_cast<size_t>(y) * width + x) * channels + c]; }
  const T& at(int x, int y, int c = 0) const { return pixels[(static_cast<size_t>(y) * width + x) * channels + c]; }
};

using ImageU8 = Image<uint8_t>;
using ImageU16 = Image<uint16_t>;
using ImageF = Image<float>;

}  // namespace binsynth
