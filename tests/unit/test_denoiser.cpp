#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <cmath>

#include "assets/primitives.h"
#include "render/denoiser.h"
#include "render/ground_truth.h"
#include "render/light_set.h"
#include "render/path_tracer.h"
#include "render/render_rgb.h"
#include "test_scenes.h"

namespace binsynth {
using namespace test;

namespace {

struct Noisy {
  ImageF color, reference;
  PixelFeatures features;
  std::vector<int32_t> ids;
};

// What the path tracer needs of a scene, and the ground truth's ids.
struct Traced {
  EmbreeDevice dev;
  EmbreeScene es;
  LightSet lights;
  TextureCache tex;
  GroundTruth gt;
  explicit Traced(const Scene& s) : es(dev, s), lights(s.lights), tex(s) { tracePrimary(es, gt); }
};

// `spp` (16) with features, a 2048-spp reference of another seed, and the ground truth's ids;
// `layered`: the tracer splits each pixel's samples by those ids.
Noisy renderNoisy(const Scene& s, bool layered = false, int spp = 16) {
  const Traced t(s);
  const auto& [dev, es, lights, tex, gt] = t;
  Noisy n;
  n.ids = gt.instance;
  PathTracerSettings st;
  st.spp = spp;
  st.seed = 1;
  if (layered) n.features.layerIds = n.ids;
  n.color = renderPathTraced(es, lights, tex, st, nullptr, &n.features);
  if (layered) {
    EXPECT_EQ(renderPathTraced(es, lights, tex, st).pixels, n.color.pixels) << "features do not change the image";
  }
  st.spp = 2048;
  st.seed = 2;
  n.reference = renderPathTraced(es, lights, tex, st);
  return n;
}

Scene litFloor() {
  Scene s = emptySceneAtOrigin(smallIntrinsics(64, 48, 200));
  s.camera.worldFromCam = worldFromCamLookAt(Vec3d(0, -40, 200), Vec3d::Zero(), Vec3d(0, 1, 0));
  s.materials[0].baseColor = Vec3f(0.6f, 0.55f, 0.5f);
  s.addInstance("floor", addModel(s, makePlane(1000, 1000)), Rigid3d::Identity(), 0);
  Light env;
  env.type = LightType::Environment;
  env.intensity = 0.2;
  s.lights = {downwardRectLight(Vec3d(40, 20, 250), Vec2d(200, 200), 4), env};
  return s;
}

double mse(const ImageF& a, const ImageF& b) {
  double s = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) s += double(a.pixels[i] - b.pixels[i]) * (a.pixels[i] - b.pixels[i]);
  return s / a.pixels.size();
}

DenoiseSettings on() {
  DenoiseSettings d;
  d.enabled = true;
  return d;
}

// litFloor with a box turned by 30 degrees standing on it: diagonal creases of one instance.
Scene turnedBoxOnTheFloor() {
  Scene s = litFloor();
  s.addInstance("box", addModel(s, makeBox(Vec3d(30, 30, 20), Vec3d(0, 0, 10))), pose({0, 0, 0}, 30), 0);
  return s;
}

// The same 4-spp render with the denoiser's ids, without (edgeSamples 1) and with (8) the last
// round's extra samples.
struct WithoutAndWithExtra {
  int spp = 4;
  ImageF plain, extra;
  PathTracerStats plainStats, extraStats;
};

WithoutAndWithExtra renderWithoutAndWithExtraSamples(const Traced& t) {
  WithoutAndWithExtra r;
  PathTracerSettings st;
  st.spp = r.spp;
  st.seed = 1;
  st.denoise.enabled = true;
  st.denoise.edgeSamples = 1;
  PixelFeatures plainF, extraF;
  plainF.layerIds = extraF.layerIds = t.gt.instance;
  r.plain = renderPathTraced(t.es, t.lights, t.tex, st, &r.plainStats, &plainF);
  st.denoise.edgeSamples = 8;
  r.extra = renderPathTraced(t.es, t.lights, t.tex, st, &r.extraStats, &extraF);
  return r;
}

}  // namespace

TEST(Denoiser, AFlatLitPlaneBecomesNoiseFree) {
  const Noisy n = renderNoisy(litFloor());
  const ImageF out = denoiseImage(n.color, n.features, n.ids, on());
  const double before = mse(n.color, n.reference), after = mse(out, n.reference);
  EXPECT_GT(before, 1e-5);
  EXPECT_LT(after, before / 8) << "raw " << before << ", denoised " << after;
  double mean = 0;
  for (float v : n.reference.pixels) mean += v;
  mean /= n.reference.pixels.size();
  EXPECT_LT(std::sqrt(after), 0.01 * mean) << "residual RMS under 1 % of the level (mean " << mean << ")";
  double worst = 0;
  for (size_t i = 0; i < out.pixels.size(); ++i) worst = std::max(worst, double(std::abs(out.pixels[i] - n.reference.pixels[i])));
  EXPECT_LT(worst, 0.03) << "no blotch left";
}

TEST(Denoiser, AnInstanceEdgeStaysWithinHalfAPixel) {
  // Two coplanar strips, bright and dark, meeting along a vertical line: only the instance id
  // and the albedo tell them apart. Per row, where the image crosses half-way between the two
  // levels must not move.
  Scene s = litFloor();
  s.instances.clear();
  Material dark = s.materials[0];
  dark.baseColor = Vec3f(0.05f, 0.05f, 0.05f);
  const int darkM = s.addMaterial(dark);
  const int strip = addModel(s, makePlane(500, 1000));
  s.addInstance("bright", strip, pose({-250 + 3.3, 0, 0}), 0);
  s.addInstance("dark", strip, pose({250 + 3.3, 0, 0}), darkM);
  const Noisy n = renderNoisy(s, true);
  const ImageF out = denoiseImage(n.color, n.features, n.ids, on());
  auto crossing = [](const ImageF& img, int y) {
    const double hi = img.at(2, y, 1), lo = img.at(img.width - 3, y, 1), mid = 0.5 * (hi + lo);
    for (int x = 0; x + 1 < img.width; ++x) {
      const double a = img.at(x, y, 1), b = img.at(x + 1, y, 1);
      if (a >= mid && b < mid) return x + (a - mid) / (a - b);
    }
    return -1.0;
  };
  int rows = 0;
  for (int y = 4; y < out.height - 4; ++y) {
    const double ref = crossing(n.reference, y), den = crossing(out, y);
    ASSERT_GT(ref, 0) << "row " << y;
    EXPECT_NEAR(den, ref, 0.5) << "row " << y;
    ++rows;
  }
  EXPECT_GT(rows, 30);
  // 4.00x less than raw with the colour sigma's count m = 16, 3.92x with m = 2 x 16 spp (the
  // default since 2026-12-21, +0.45-1.6 dB on the benchmark scenes at 16-64 spp).
  EXPECT_LT(mse(out, n.reference), mse(n.color, n.reference) / 3.5);
}

TEST(Denoiser, InstanceEdgePixelsAloneTakeTheExtraSamples) {
  // Two coplanar strips; with ids and edgeSamples 8, the pixels whose 3x3 neighbourhood holds
  // another id take 8 x spp samples, every other pixel stays byte-identical to a plain render.
  Scene s = litFloor();
  s.instances.clear();
  const int strip = addModel(s, makePlane(500, 1000));
  s.addInstance("left", strip, pose({-250 + 3.3, 0, 0}), 0);
  s.addInstance("right", strip, pose({250 + 3.3, 0, 0}), 0);
  const Traced t(s);
  const GroundTruth& gt = t.gt;
  const WithoutAndWithExtra r = renderWithoutAndWithExtraSamples(t);
  const int w = gt.width, h = gt.height;
  int edges = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      bool edge = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (x + dx >= 0 && y + dy >= 0 && x + dx < w && y + dy < h && gt.instance[gt.index(x + dx, y + dy)] != gt.instance[gt.index(x, y)]) edge = true;
      edges += edge;
      bool same = true;
      for (int c = 0; c < 3; ++c) same = same && r.plain.at(x, y, c) == r.extra.at(x, y, c);
      EXPECT_EQ(same, !edge) << x << "," << y;
    }
  EXPECT_GE(edges, 2 * h);  // a seam two pixels wide down the image
  EXPECT_EQ(r.plainStats.samples, int64_t(r.spp) * w * h);
  EXPECT_EQ(r.extraStats.samples, int64_t(r.spp) * (w * h + 7 * edges));
}

TEST(Denoiser, PoolingShareIsOneOnAFlatRegionAndLowOnAThinDiagonalRim) {
  // 64x32 pixels facing the camera, with rims one pixel wide turned by 90 degrees: a vertical one
  // (x = 40) and a diagonal one (x - y = 2), and an instance edge between x = 51 and 52.
  const int w = 64, h = 32;
  PixelFeatures f;
  f.albedo = ImageF(w, h, 3, 0.5f), f.normal = ImageF(w, h, 3, 0.0f), f.depth = ImageF(w, h, 1, 300.0f);
  std::vector<int32_t> ids(size_t(w) * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      f.normal.at(x, y, x == 40 || x - y == 2 ? 0 : 2) = 1.0f;
      if (x >= 52) ids[size_t(y) * w + x] = 1;
    }
  const std::vector<float> share = poolingShare(f, ids, on());
  auto at = [&](int x, int y) { return share[size_t(y) * w + x]; };
  const double k0 = 3.0 / 8, k1 = 1.0 / 4, k2 = 1.0 / 16;  // the B3 kernel's taps
  EXPECT_NEAR(at(28, 8), 1.0, 1e-5) << "flat";
  EXPECT_NEAR(at(40, 16), k0, 1e-5) << "a straight rim pools along its length only";
  EXPECT_NEAR(at(18, 16), k0 * k0 + 2 * k1 * k1 + 2 * k2 * k2, 1e-5) << "a diagonal one, along the kernel's thin diagonal";
  EXPECT_LT(at(18, 16), DenoiseSettings{}.poolShare);
  EXPECT_GT(at(40, 16), DenoiseSettings{}.poolShare);
  EXPECT_NEAR(at(52, 16), k0 + k1 + k2, 1e-5) << "beside a straight instance edge: one side of the kernel";
  EXPECT_NEAR(at(51, 16), k0 + k1 + k2, 1e-5);
  EXPECT_NEAR(at(63, 31), (k0 + k1 + k2) * (k0 + k1 + k2), 1e-5) << "an image corner: a quarter of the kernel";
  EXPECT_GT(at(63, 31), DenoiseSettings{}.poolShare) << "the image corner alone does not make a pixel hard";
}

TEST(Denoiser, CreasePixelsTakeTheExtraSamplesToo) {
  // A box on the floor, seen from above and in front: besides the instance edges, the pixels
  // along the box's own creases (one id, the normal turns) take edgeSamples x spp samples.
  const Scene s = turnedBoxOnTheFloor();  // Traced's EmbreeScene refers to it
  const Traced t(s);
  const GroundTruth& gt = t.gt;
  const WithoutAndWithExtra r = renderWithoutAndWithExtraSamples(t);
  const int w = gt.width, h = gt.height;
  int creasePixels = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      bool same = true;
      for (int c = 0; c < 3; ++c) same = same && r.plain.at(x, y, c) == r.extra.at(x, y, c);
      if (same) continue;
      // Resampled and not at an instance edge: a normal in its 5x5 neighbourhood (same id)
      // turns by more than 25 degrees.
      bool idEdge = false, turn = false;
      const int32_t id = gt.instance[gt.index(x, y)];
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const int qx = x + dx, qy = y + dy;
          if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
          const int32_t q = gt.instance[gt.index(qx, qy)];
          if (q != id && std::abs(dx) <= 1 && std::abs(dy) <= 1) idEdge = true;
          if (q == id && gt.normal[gt.index(x, y)].dot(gt.normal[gt.index(qx, qy)]) < 0.9f) turn = true;
        }
      if (idEdge) continue;
      EXPECT_TRUE(turn) << "resampled without an edge or a crease near: " << x << "," << y;
      ++creasePixels;
    }
  EXPECT_GE(creasePixels, 10) << "the box's creases are diagonal, 20-30 px long";
}

TEST(Denoiser, SameResultOnOneAndTwoThreads) {
  const Noisy n = renderNoisy(litFloor());
  ImageF a, b;
  tbb::task_arena(1).execute([&] { a = denoiseImage(n.color, n.features, n.ids, on()); });
  tbb::task_arena(2).execute([&] { b = denoiseImage(n.color, n.features, n.ids, on()); });
  EXPECT_EQ(a.pixels, b.pixels);
}

TEST(Denoiser, TheWholeDenoisedRenderIsTheSameOnOneAndTwoThreads) {
  // The tracer's main rounds, the pooling share that picks the last round's pixels, that round
  // and the filter, as `generate` runs them: the same bytes on any thread count.
  const Scene s = turnedBoxOnTheFloor();  // Traced's EmbreeScene refers to it
  const Traced t(s);
  PathTracerSettings st;
  st.spp = 4;
  st.seed = 3;
  st.denoise = on();
  ImageF a, b;
  tbb::task_arena(1).execute([&] { a = renderRgb(t.es, t.lights, t.tex, st, t.gt); });
  tbb::task_arena(2).execute([&] { b = renderRgb(t.es, t.lights, t.tex, st, t.gt); });
  EXPECT_EQ(a.pixels, b.pixels);
  st.denoise.enabled = false;
  EXPECT_NE(renderRgb(t.es, t.lights, t.tex, st, t.gt).pixels, a.pixels) << "the denoiser ran";
}

TEST(Denoiser, OneSamplePerPixelIsFilteredToo) {
  // One sample has no sample variance (the tracer writes 0, which alone would stop all pooling):
  // the neighbours' spread stands in for it.
  const Noisy n = renderNoisy(litFloor(), false, 1);
  ASSERT_EQ(n.features.ownSamples.at(10, 10), 1.0f);
  ASSERT_EQ(n.features.variance.at(10, 10), 0.0f);
  const ImageF out = denoiseImage(n.color, n.features, n.ids, on());
  const double before = mse(n.color, n.reference), after = mse(out, n.reference);
  EXPECT_LT(after, before / 8) << "raw " << before << ", denoised " << after;
}

TEST(Denoiser, FeaturesAreTheFirstHitsMeans) {
  const Noisy n = renderNoisy(litFloor());
  // The floor fills the image: albedo = its base colour, normal = +z, depth = the ray length.
  for (int y = 0; y < n.color.height; y += 7)
    for (int x = 0; x < n.color.width; x += 7) {
      EXPECT_NEAR(n.features.albedo.at(x, y, 0), 0.6, 1e-5);
      EXPECT_NEAR(n.features.normal.at(x, y, 2), 1.0, 1e-5);
      EXPECT_GT(n.features.depth.at(x, y), 150);
      EXPECT_GT(n.features.variance.at(x, y), 0);
      EXPECT_EQ(n.features.ownSamples.at(x, y), 16.0f);
    }
  EXPECT_EQ(n.features.spp, 16);
}

TEST(Denoiser, TheColourWeightWidensWhereTheVarianceRestsOnFewSamples) {
  // 4 spp on the lit floor: most pixels' sample variance is below the true one (a path tracer's
  // luminance samples are skewed), and a fixed colour sigma leaves them unpooled.
  const Noisy n = renderNoisy(litFloor(), false, 4);
  ASSERT_EQ(n.features.ownSamples.at(10, 10), 4.0f);
  const DenoiseSettings d = on();
  ASSERT_GT(d.colorSigmaSamples, d.colorSigmaSamplesPerSpp * 4);  // m = colorSigmaSamples at 4 spp
  DenoiseSettings fixed = d, wide = d;
  fixed.colorSigmaSamples = fixed.colorSigmaSamplesPerSpp = 0;
  wide.colorSigmaSamples = wide.colorSigmaSamplesPerSpp = 0, wide.colorSigma = d.colorSigma * (1 + d.colorSigmaSamples / 4);
  const ImageF out = denoiseImage(n.color, n.features, n.ids, d);
  // The sigma of a 4-sample pixel is colorSigma (1 + colorSigmaSamples / 4).
  const ImageF outWide = denoiseImage(n.color, n.features, n.ids, wide);
  for (size_t i = 0; i < out.pixels.size(); ++i) ASSERT_NEAR(out.pixels[i], outWide.pixels[i], 1e-5f * (1 + std::abs(out.pixels[i]))) << i;
  // Without the sample counts, the sigma is colorSigma.
  PixelFeatures uncounted = n.features;
  uncounted.ownSamples = ImageF();
  const ImageF outFixed = denoiseImage(n.color, n.features, n.ids, fixed);
  EXPECT_EQ(denoiseImage(n.color, uncounted, n.ids, d).pixels, outFixed.pixels);
  const double widened = mse(out, n.reference), narrow = mse(outFixed, n.reference), before = mse(n.color, n.reference);
  EXPECT_LT(widened, narrow / 2) << "raw " << before << ", fixed sigma " << narrow << ", widened " << widened;
}

TEST(Denoiser, TheColourSigmasSampleCountGrowsWithTheSpp) {
  // m = max(colorSigmaSamples, colorSigmaSamplesPerSpp x spp): 16 at 4 spp (the test above),
  // 2 x 32 = 64 at 32 spp.
  const Noisy n = renderNoisy(litFloor(), false, 32);
  ASSERT_EQ(n.features.spp, 32);
  const DenoiseSettings d = on();
  ASSERT_GT(d.colorSigmaSamplesPerSpp * 32, d.colorSigmaSamples);
  DenoiseSettings asCount = d, floorOnly = d;
  asCount.colorSigmaSamples = d.colorSigmaSamplesPerSpp * 32, asCount.colorSigmaSamplesPerSpp = 0;
  floorOnly.colorSigmaSamplesPerSpp = 0;
  const ImageF out = denoiseImage(n.color, n.features, n.ids, d);
  EXPECT_EQ(out.pixels, denoiseImage(n.color, n.features, n.ids, asCount).pixels);
  EXPECT_NE(out.pixels, denoiseImage(n.color, n.features, n.ids, floorOnly).pixels);
  // Features of an unknown spp (0) leave the floor alone.
  PixelFeatures unknown = n.features;
  unknown.spp = 0;
  EXPECT_EQ(denoiseImage(n.color, unknown, n.ids, d).pixels, denoiseImage(n.color, n.features, n.ids, floorOnly).pixels);
}

namespace {

// Features of a flat, evenly textured plane of 16-sample pixels, facing the camera: ids per
// pixel from `id(x, y)`, demodulated colour from `colour(x, y)` (albedo 0.5), and a variance of
// the demodulated luminance of `variance` everywhere (the colour itself noise-free).
template <class Id, class Colour>
std::pair<ImageF, PixelFeatures> syntheticPlane(int w, int h, const Id& id, const Colour& colour, float variance, std::vector<int32_t>& ids) {
  ImageF c(w, h, 3);
  PixelFeatures f;
  f.albedo = ImageF(w, h, 3, 0.5f), f.normal = ImageF(w, h, 3, 0.0f), f.depth = ImageF(w, h, 1, 100.0f);
  f.variance = ImageF(w, h, 1, variance * 0.25f), f.ownSamples = ImageF(w, h, 1, 16.0f);
  f.spp = 16;
  ids.assign(size_t(w) * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      f.normal.at(x, y, 2) = 1.0f;
      ids[size_t(y) * w + x] = id(x, y);
      for (int ch = 0; ch < 3; ++ch) c.at(x, y, ch) = 0.5f * colour(x, y);
    }
  return {c, f};
}

}  // namespace

TEST(Denoiser, PlaneFitsKeepAShadingRampBesideAnInstanceEdge) {
  // A brightness ramp along x on instance 1 (x < 24) beside instance 2: at the edge the weights
  // keep one side of the kernel, and a weighted mean of the ramp is biased towards it; a plane
  // fitted to the taps reproduces the ramp, whatever the weights.
  std::vector<int32_t> ids;
  const auto [color, f] = syntheticPlane(
      48, 32, [](int x, int) { return x < 24 ? 1 : 2; }, [](int x, int y) { return 0.2f + 0.01f * x + 0.002f * y; }, 1e-4f, ids);
  DenoiseSettings planes = on(), means = on();
  planes.passes = planes.firstOrderPasses = 2;
  means.passes = 2, means.firstOrderPasses = 0;
  const ImageF outPlanes = denoiseImage(color, f, ids, planes), outMeans = denoiseImage(color, f, ids, means);
  double worstPlanes = 0, worstMeans = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 48; ++x) {
      worstPlanes = std::max(worstPlanes, double(std::abs(outPlanes.at(x, y, 1) - color.at(x, y, 1))));
      worstMeans = std::max(worstMeans, double(std::abs(outMeans.at(x, y, 1) - color.at(x, y, 1))));
    }
  EXPECT_LT(worstPlanes, 1e-5) << "the ramp is reproduced";
  EXPECT_GT(worstMeans, 2e-3) << "a weighted mean is biased at the edge (the test can fail)";
  // With the defaults (a third pass of means, at 4 px), the edge columns' error is a fraction.
  const ImageF outDefault = denoiseImage(color, f, ids, on());
  DenoiseSettings zeroth = on();
  zeroth.firstOrderPasses = 0;
  const ImageF outZeroth = denoiseImage(color, f, ids, zeroth);
  double errDefault = 0, errZeroth = 0;
  for (int y = 4; y < 28; ++y)
    for (int x : {22, 23, 24, 25}) {
      errDefault += std::abs(outDefault.at(x, y, 1) - color.at(x, y, 1));
      errZeroth += std::abs(outZeroth.at(x, y, 1) - color.at(x, y, 1));
    }
  EXPECT_LT(errDefault, errZeroth / 4) << "defaults " << errDefault << ", means only " << errZeroth;
}

TEST(Denoiser, APlaneFitOnAOnePixelRimFallsBackToTheMean) {
  // A 1-px horizontal rim of its own instance: its taps lie on one line, the plane is not
  // determined, and the rim keeps the weighted mean (finite, the same as without plane fits).
  // One pass: in later ones the rim's colour weight would see its neighbours' variance (the
  // variance is blurred over 3x3 whatever the ids), which the plane fits change.
  std::vector<int32_t> ids;
  const auto [color, f] = syntheticPlane(
      40, 24, [](int, int y) { return y == 12 ? 7 : 1; }, [](int x, int y) { return 0.3f + 0.05f * float((x * 7 + y * 13) % 5); }, 1e-3f, ids);
  DenoiseSettings plane = on(), zeroth = on();
  plane.passes = zeroth.passes = 1;
  plane.firstOrderPasses = 1, zeroth.firstOrderPasses = 0;
  const ImageF out = denoiseImage(color, f, ids, plane), outZeroth = denoiseImage(color, f, ids, zeroth);
  for (int x = 0; x < 40; ++x)
    for (int ch = 0; ch < 3; ++ch) {
      ASSERT_TRUE(std::isfinite(out.at(x, 12, ch))) << x;
      EXPECT_EQ(out.at(x, 12, ch), outZeroth.at(x, 12, ch)) << x;
    }
  for (float v : denoiseImage(color, f, ids, on()).pixels) ASSERT_TRUE(std::isfinite(v));
  EXPECT_NE(out.pixels, outZeroth.pixels) << "elsewhere the planes change the result";
}


TEST(Denoiser, TextureEdgesTakeTheExtraSamplesAndComeOutCloser) {
  // The lit floor wearing stripes (a box-projected 2-colour texture): one instance, flat, so the
  // only hard pixels are those whose samples see both stripes. They take the extra samples, and
  // the denoised image is closer to the reference there than without them.
  Scene s = litFloor();
  ImageF stripes(16, 16, 3);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      for (int c = 0; c < 3; ++c) stripes.at(x, y, c) = x < 8 ? 0.7f : 0.05f;
  s.materials[0].baseColor = Vec3f::Ones();
  s.materials[0].baseColorImage = std::make_shared<const ImageF>(stripes);
  s.materials[0].projectionTileMm = 24;
  const Traced t(s);
  auto render = [&](double albedoEdge, double poolShare, int edgeSamples, PathTracerStats& stats, PixelFeatures& f) {
    PathTracerSettings st;
    st.spp = 8, st.seed = 1;
    st.denoise.enabled = true;
    st.denoise.edgeSamples = edgeSamples, st.denoise.albedoEdge = albedoEdge, st.denoise.poolShare = poolShare;
    f.layerIds = t.gt.instance;
    return renderPathTraced(t.es, t.lights, t.tex, st, &stats, &f);
  };
  // Texture edges alone (no pooling-share criterion): nothing is hard without them.
  PathTracerStats plainStats, offStats, onStats;
  PixelFeatures plainF, offF, onF;
  render(0.05, 0, 1, plainStats, plainF);
  render(0, 0, 8, offStats, offF);
  render(0.05, 0, 8, onStats, onF);
  const int64_t pixels = int64_t(t.gt.width) * t.gt.height;
  EXPECT_EQ(offStats.samples, plainStats.samples) << "without texture edges nothing on a flat floor is hard";
  const int64_t extraPixels = (onStats.samples - plainStats.samples) / (7 * 8);
  EXPECT_GT(extraPixels, 100) << "the stripes' edges cross the 64 x 48 image several times";
  EXPECT_LT(extraPixels, pixels / 3);
  // With the default pooling share too: closer to the reference than the pooling share alone.
  PathTracerSettings ref;
  ref.spp = 2048, ref.seed = 2;
  const ImageF reference = renderPathTraced(t.es, t.lights, t.tex, ref);
  PathTracerStats a, b;
  PixelFeatures fa, fb;
  const ImageF with = render(0.05, 0.3, 8, a, fa), without = render(0, 0.3, 8, b, fb);
  const double mseWith = mse(denoiseImage(with, fa, t.gt.instance, binsynth::on()), reference);
  const double mseWithout = mse(denoiseImage(without, fb, t.gt.instance, binsynth::on()), reference);
  std::printf("texture edges: %lld extra pixels; MSE %.3g with them, %.3g without (%lld vs %lld samples)\n", (long long)extraPixels, mseWith,
              mseWithout, (long long)a.samples, (long long)b.samples);
  EXPECT_LT(mseWith, 0.9 * mseWithout);
}

}  // namespace binsynth
