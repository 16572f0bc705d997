// Photometric augmentations: each does what its name says on images whose answer is known, and
// the pipeline is a pure function of its random stream.
#include <gtest/gtest.h>

#include <cmath>

#include "image/augment.h"

namespace binsynth {
namespace {

ImageU8 ramp() {
  ImageU8 img(64, 48, 3);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < 3; ++c) img.at(x, y, c) = static_cast<uint8_t>((x * 4 + y * 2 + c * 30) % 256);
  return img;
}

ImageU8 apply(AugmentParams p, ImageU8 img, uint64_t seed = 1) {
  p.probability = 1;
  Rng rng(seed);
  makeAugmentation(p)->apply(img, rng);
  return img;
}

double mean(const ImageU8& img) {
  double s = 0;
  for (uint8_t v : img.pixels) s += v;
  return s / img.pixels.size();
}

TEST(Augment, PointOperationsFollowTheirFormulas) {
  const ImageU8 in(8, 8, 3, 100);
  AugmentParams add{"add", 1, 20, 20};
  EXPECT_EQ(apply(add, in).pixels, ImageU8(8, 8, 3, 120).pixels);
  AugmentParams mul{"multiply", 1, 1.5, 1.5};
  EXPECT_EQ(apply(mul, in).pixels, ImageU8(8, 8, 3, 150).pixels);
  AugmentParams contrast{"contrast", 1, 2, 2};
  EXPECT_EQ(apply(contrast, in).pixels, ImageU8(8, 8, 3, 72).pixels);  // 128 + 2 (100 - 128)
  EXPECT_EQ(apply(contrast, ImageU8(4, 4, 3, 128)).pixels, ImageU8(4, 4, 3, 128).pixels);
  AugmentParams inv{"invert", 1};
  inv.channelProbability = 1;
  EXPECT_EQ(apply(inv, in).pixels, ImageU8(8, 8, 3, 155).pixels);
  // Per channel: the three channels get different values.
  AugmentParams perChannel{"add", 1, -50, 50, 1.0};
  const ImageU8 out = apply(perChannel, in);
  EXPECT_FALSE(out.at(0, 0, 0) == out.at(0, 0, 1) && out.at(0, 0, 1) == out.at(0, 0, 2));
}

TEST(Augment, BlursKeepConstantImagesAndSmoothEdges) {
  const ImageU8 flat(32, 32, 3, 77);
  EXPECT_EQ(apply({"gaussian_blur", 1, 1.5, 1.5}, flat).pixels, flat.pixels);
  EXPECT_EQ(apply({"motion_blur", 1, 7, 7}, flat).pixels, flat.pixels);
  ImageU8 edge(32, 32, 3, 0);
  for (int y = 0; y < 32; ++y)
    for (int x = 16; x < 32; ++x)
      for (int c = 0; c < 3; ++c) edge.at(x, y, c) = 200;
  const ImageU8 b = apply({"gaussian_blur", 1, 2, 2}, edge);
  EXPECT_GT(b.at(15, 10, 0), 40);
  EXPECT_LT(b.at(16, 10, 0), 160);
  EXPECT_NEAR(mean(b), mean(edge), 1.0);
}

TEST(Augment, NoiseAndDropoutHaveTheirStatistics) {
  const ImageU8 in(200, 200, 3, 128);
  const ImageU8 n = apply({"noise", 1, 10, 10}, in);
  double s2 = 0;
  for (uint8_t v : n.pixels) s2 += (v - 128.0) * (v - 128.0);
  EXPECT_NEAR(std::sqrt(s2 / n.pixels.size()), 10, 0.5);
  AugmentParams drop{"coarse_dropout", 1, 0.3, 0.3};
  drop.size = 0.05;
  const ImageU8 d = apply(drop, in);
  int black = 0;
  for (size_t i = 0; i < d.pixels.size(); i += 3) black += d.pixels[i] == 0;
  EXPECT_NEAR(black / 40000.0, 0.3, 0.08);
}

TEST(Augment, PipelineIsAFunctionOfItsStream) {
  const std::vector<AugmentParams> ops = {{"add", 0.5, -25, 25, 0.3}, {"gaussian_blur", 0.5, 0, 1.2}, {"invert", 0.3}, {"noise", 0.5, 0, 8}};
  const AugmentationPipeline p(ops);
  ImageU8 a = ramp(), b = ramp(), c = ramp();
  Rng r1(9), r2(9), r3(10);
  p.apply(a, r1);
  p.apply(b, r2);
  p.apply(c, r3);
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_NE(a.pixels, c.pixels);
  EXPECT_THROW(makeAugmentation({"sharpen"}), std::invalid_argument);
  EXPECT_THROW(makeAugmentation({"add", 1, 5, -5}), std::invalid_argument);
}

}  // namespace
}  // namespace binsynth
