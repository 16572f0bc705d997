#include <gtest/gtest.h>

#include "core/rng.h"
#include "dataset/coco_rle.h"
#include "image/image_io.h"
#include "temp_dir.h"

namespace binsynth {

TEST(CocoRle, ColumnMajorRunsStartingWithZeros) {
  ImageU8 m(3, 2, 1, 0);  // W = 3, H = 2
  m.at(0, 0) = 255;       // first pixel set: counts start with a zero-length run
  m.at(1, 1) = 255;
  m.at(2, 0) = 255;
  m.at(2, 1) = 255;
  // Column-major order: (0,0)=1 (0,1)=0 (1,0)=0 (1,1)=1 (2,0)=1 (2,1)=1
  EXPECT_EQ(encodeRle(m), (std::vector<uint32_t>{0, 1, 2, 3}));
  ImageU8 empty(4, 4, 1, 0);
  EXPECT_EQ(encodeRle(empty), (std::vector<uint32_t>{16}));
}

TEST(CocoRle, RoundTripThroughPngMasks) {
  test::TempDir d;
  Rng rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const int W = 17 + trial, H = 11 + 2 * trial;
    ImageU8 m(W, H, 1, 0);
    // Blobs, so runs are long and short.
    for (int b = 0; b < 3; ++b) {
      const int cx = int(rng.uniformInt(0, W - 1)), cy = int(rng.uniformInt(0, H - 1)), r = int(rng.uniformInt(1, 6));
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
          if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) m.at(x, y) = 255;
    }
    writePng(d.path() / "m.png", m);
    const ImageU8 back = readImageU8(d.path() / "m.png");
    const auto counts = encodeRle(back);
    uint64_t sum = 0;
    for (uint32_t c : counts) sum += c;
    EXPECT_EQ(sum, uint64_t(W) * H);
    EXPECT_EQ(decodeRle(counts, H, W).pixels, m.pixels);
  }
  EXPECT_THROW(decodeRle({5, 5}, 2, 2), std::invalid_argument);
}

}  // namespace binsynth
