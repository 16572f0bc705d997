#include "dataset/coco_rle.h"

#include <stdexcept>

namespace binsynth {

std::vector<uint32_t> encodeRle(const ImageU8& mask) {
  std::vector<uint32_t> counts;
  bool current = false;
  uint32_t run = 0;
  for (int x = 0; x < mask.width; ++x)
    for (int y = 0; y < mask.height; ++y) {
      const bool v = mask.at(x, y) != 0;
      if (v != current) {
        counts.push_back(run);
        run = 0;
        current = v;
      }
      ++run;
    }
  counts.push_back(run);
  return counts;
}

ImageU8 decodeRle(const std::vector<uint32_t>& counts, int height, int width) {
  ImageU8 m(width, height, 1, 0);
  size_t pos = 0;
  bool value = false;
  for (uint32_t c : counts) {
    for (uint32_t k = 0; k < c; ++k, ++pos) {
      if (pos >= size_t(width) * height) throw std::invalid_argument("RLE counts exceed the mask size");
      if (value) m.at(static_cast<int>(pos / height), static_cast<int>(pos % height)) = 255;
    }
    value = !value;
  }
  if (pos != size_t(width) * height) throw std::invalid_argument("RLE counts do not sum to height * width");
  return m;
}

}  // namespace binsynth
