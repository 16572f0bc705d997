// Textures: mip levels chosen by footprint, packed maps against separate lookups, DirectX normals.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "image/image_io.h"
#include "render/texture.h"
#include "temp_dir.h"

using namespace binsynth;

namespace {

// sRGB-decoded value of an 8-bit code, written out (IEC 61966-2-1), not taken from the code.
double srgbDecoded(int code) {
  const double c = code / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// A 64 x 64 texture of 1-texel squares: codes a and b (every channel).
std::string writeFineChecker(const test::TempDir& dir, const std::string& name, int a, int b, int channels = 3) {
  ImageU8 img(64, 64, channels);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < channels; ++c) img.at(x, y, c) = static_cast<uint8_t>((x + y) % 2 ? a : b);
  const auto file = dir.path() / name;
  writePng(file, img);
  return file.string();
}

// The uv of texel (x, y)'s centre (v up: row 0 is the top of the image).
Vec2d texelCentre(int x, int y, int size = 64) { return {(x + 0.5) / size, 1.0 - (y + 0.5) / size}; }

}  // namespace

TEST(Texture, FinestLevelReadsTexelsAndACoarseFootprintReadsTheMean) {
  test::TempDir dir;
  const Texture colour(writeFineChecker(dir, "c.png", 230, 20), true);
  // At texel centres the finest level returns the texel itself (its sRGB code decoded).
  EXPECT_NEAR(colour.lookup(texelCentre(0, 0)).x(), srgbDecoded(20), 1e-6);
  EXPECT_NEAR(colour.lookup(texelCentre(1, 0)).x(), srgbDecoded(230), 1e-6);
  // Under two texels wide (1.9 / 64 uv): still the finest level.
  const double w19 = 1.9 / 64;
  EXPECT_NEAR(colour.lookup(texelCentre(1, 0), w19 * w19).x(), srgbDecoded(230), 1e-6);
  // Four texels wide: level 2 (16 x 16), each texel the mean of a 4 x 4 block = the mean of the
  // two linear values, re-encoded to 8 bits (so within one code of it).
  const double mean = 0.5 * (srgbDecoded(230) + srgbDecoded(20));
  const double w4 = 4.0 / 64;
  const double v = colour.lookup(texelCentre(5, 9), w4 * w4).x();
  EXPECT_NEAR(v, mean, 1.5 * (srgbDecoded(171) - srgbDecoded(170)));
  // A linear (non-colour) map averages the codes themselves.
  const Texture rough(writeFineChecker(dir, "r.png", 200, 40, 1), false);
  EXPECT_NEAR(rough.lookupChannel(texelCentre(3, 3), 0, w4 * w4), 120.0 / 255, 0.5 / 255);
  EXPECT_NEAR(rough.lookupChannel(texelCentre(3, 3), 0), 40.0 / 255, 1e-6);
  // Huge, infinite and NaN footprints: the coarsest level (1 x 1) or the finest, never a crash.
  EXPECT_NEAR(rough.lookupChannel({0.3, 0.7}, 0, 1e300), 120.0 / 255, 0.5 / 255);
  EXPECT_NEAR(rough.lookupChannel({0.3, 0.7}, 0, INFINITY), 120.0 / 255, 0.5 / 255);
  EXPECT_TRUE(std::isfinite(rough.lookupChannel({0.3, 0.7}, 0, NAN)));
  EXPECT_TRUE(std::isfinite(rough.lookupChannel({1e300, -1e300}, 0)));
}

TEST(Texture, OddSizesMipDownToOneTexel) {
  test::TempDir dir;
  ImageU8 img(37, 5, 1);
  for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = static_cast<uint8_t>(i * 7);
  writePng(dir.path() / "odd.png", img);
  const Texture t((dir.path() / "odd.png").string(), false);
  for (const double w : {0.0, 0.05, 0.1, 0.3, 1.0, 10.0}) EXPECT_TRUE(std::isfinite(t.lookupChannel({0.41, 0.13}, 0, w * w))) << w;
}

TEST(Texture, PackedMapsEqualTheSeparateLookups) {
  test::TempDir dir;
  // Three maps of one size with different content per channel.
  std::mt19937 rng(3);
  auto randomMap = [&](const std::string& name, int channels) {
    ImageU8 img(48, 48, channels);
    for (auto& v : img.pixels) v = static_cast<uint8_t>(rng() % 256);
    writePng(dir.path() / name, img);
    return (dir.path() / name).string();
  };
  MapFiles f{randomMap("c.png", 3), randomMap("n.png", 3), randomMap("orm.png", 3), "", 1, 0, false};
  f.metallic = f.roughness, f.metallicChannel = 2;  // glTF's occlusion-roughness-metallic layout
  const PackedMaps packed(f);
  ASSERT_FALSE(packed.empty());
  const Texture c(f.color, true), n(f.normal, false), orm(f.roughness, false);
  std::uniform_real_distribution<double> u(-3, 3), w(0, 0.3);
  for (int i = 0; i < 2000; ++i) {
    const Vec2d uv(u(rng), u(rng));
    const double fp = i % 2 ? 0.0 : std::pow(w(rng), 2);
    MapValues v;
    packed.sample(uv, fp, v);
    EXPECT_LT((v.color - c.lookup(uv, fp)).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LT((v.normal - n.lookup(uv, fp)).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_NEAR(v.roughness, orm.lookupChannel(uv, 1, fp), 1e-6);
    EXPECT_NEAR(v.metallic, orm.lookupChannel(uv, 2, fp), 1e-6);
  }
  // Maps of different sizes, or fewer than two, are not packed.
  MapFiles mixed{f.color, (dir.path() / "small.png").string(), "", "", 0, 0, false};
  writePng(mixed.normal, ImageU8(16, 16, 3, 128));
  EXPECT_TRUE(PackedMaps(mixed).empty());
}

TEST(Texture, DirectXNormalsLookUpAsTheOpenGLMapAtEveryLevel) {
  test::TempDir dir;
  std::mt19937 rng(5);
  ImageU8 gl(32, 32, 3), dx(32, 32, 3);
  for (size_t i = 0; i < gl.pixels.size(); ++i) {
    gl.pixels[i] = static_cast<uint8_t>(rng() % 256);
    dx.pixels[i] = i % 3 == 1 ? static_cast<uint8_t>(255 - gl.pixels[i]) : gl.pixels[i];  // green flipped
  }
  writePng(dir.path() / "gl.png", gl);
  writePng(dir.path() / "dx.png", dx);
  writePng(dir.path() / "c.png", ImageU8(32, 32, 3, 90));
  const PackedMaps a(MapFiles{(dir.path() / "c.png").string(), (dir.path() / "gl.png").string(), "", "", 0, 0, false});
  const PackedMaps b(MapFiles{(dir.path() / "c.png").string(), (dir.path() / "dx.png").string(), "", "", 0, 0, true});
  for (int i = 0; i < 500; ++i) {
    const Vec2d uv(std::uniform_real_distribution<double>(0, 1)(rng), std::uniform_real_distribution<double>(0, 1)(rng));
    const double fp = std::pow(i * 0.002, 2);
    MapValues va, vb;
    a.sample(uv, fp, va);
    b.sample(uv, fp, vb);
    EXPECT_LT((va.normal - vb.normal).cwiseAbs().maxCoeff(), 1e-6) << i;
  }
}
