#pragma once
// COCO uncompressed RLE (what bop_toolkit's pycoco_utils.binary_mask_to_rle writes): run
// lengths over the mask flattened in column-major (Fortran) order, starting with a run of
// zeros (0 when the first pixel is set); the counts sum to H * W; size = [H, W].
#include <cstdint>
#include <vector>

#include "image/image.h"

namespace binsynth {

std::vector<uint32_t> encodeRle(const ImageU8& mask);  // non-zero = set
ImageU8 decodeRle(const std::vector<uint32_t>& counts, int height, int width);  // 0/255

}  // namespace binsynth
