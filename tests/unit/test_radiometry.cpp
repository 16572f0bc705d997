// The path tracer's mean image is fixed; only its noise may change. The expected means were
// measured at 8192 spp with the integrator before the sampling changes of issue #11 (uniform
// sphere sampling of the constant sky, area sampling of rect lights): a change of sampling
// that moves them is a bias (the tolerance, 0.3 %, is about 4 standard deviations of the mean).
// The variance test pins how much noise 16 spp leaves.
#include <gtest/gtest.h>

#include <cmath>

#include "image/image_io.h"
#include "render/light_set.h"
#include "render/path_tracer.h"
#include "temp_dir.h"
#include "test_scenes.h"

namespace binsynth {
using namespace test;

namespace {

// Measured with the integrator of commit 35e30bb (before the changes): the 8192-spp means, and
// the MSE of 16 spp (constant sky 0.00813607, sky map 0.00442122).
constexpr double kConstMeanR = 0.278531077, kConstMeanG = 0.251399569, kConstMeanB = 0.224707089;
constexpr double kMapMeanR = 0.445060801, kMapMeanG = 0.402853070, kMapMeanB = 0.361287284;
// After: 0.00249352 and 0.00236168 (rect lights by solid angle, the constant sky handled as
// Cycles does, lights picked by their irradiance at the scene centre), then 0.00185451 and
// 0.00225823 (the light and the BSDF lobe chosen with the coordinate that then places the
// sample, rescaled), then 0.00182446 and 0.00175085 (Russian roulette from the second
// bounce's hit on, as Cycles). A change of sampling that adds more than 5 % of noise fails.
// (The stuck lobes' sky ray drawn from all lobes, 2026-12-21, left the constant sky's at
// 0.00183443: this small scene barely moves; the benchmark's const_env gained 0.5-0.9 dB.)
constexpr double kConstMse16 = 0.00182446 * 1.05, kMapMse16 = 0.00175085 * 1.05;

// A floor, a grey sphere and a metal box lit by a rect light and a sphere light, under a
// constant sky (BlenderProc's bounce limits: 3, no glossy continuation) or, with `skyMap`, an
// equirectangular sky with a bright patch (4 bounces, 2 glossy).
Scene radiometryScene(const std::string& skyMap) {
  Scene s = emptySceneAtOrigin(smallIntrinsics(24, 18, 20));
  s.camera.worldFromCam = worldFromCamLookAt(Vec3d(20, -30, 300), Vec3d::Zero(), Vec3d(0, 1, 0));
  s.materials[0].baseColor = Vec3f(0.5f, 0.45f, 0.4f);
  Material grey, metal;
  grey.baseColor = Vec3f(0.3f, 0.3f, 0.31f), grey.roughness = 0.4f;
  metal.baseColor = Vec3f(0.7f, 0.6f, 0.5f), metal.metallic = 1.0f, metal.roughness = 0.3f;
  const int greyM = s.addMaterial(grey), metalM = s.addMaterial(metal);
  s.addInstance("floor", addModel(s, makePlane(800, 800)), Rigid3d::Identity(), 0);
  s.addInstance("ball", addModel(s, makeSphere(40, 16, 32)), pose({-40, 20, 40}), greyM);
  s.addInstance("box", addModel(s, makeBox(Vec3d(60, 40, 30))), pose({50, -30, 15}, 30), metalM);
  Light sphere;
  sphere.type = LightType::Sphere;
  sphere.position = Vec3d(-150, 80, 200), sphere.radius = 15, sphere.intensity = 20;
  Light env;
  env.type = LightType::Environment;
  env.intensity = 0.3;
  env.envMap = skyMap;
  s.lights = {downwardRectLight(Vec3d(30, 0, 300), Vec2d(200, 150), 3), sphere, env};
  return s;
}

std::string writeSkyMap(const TempDir& dir) {
  ImageF map(32, 16, 3, 0.2f);
  for (int y = 2; y < 5; ++y)
    for (int x = 4; x < 8; ++x)
      for (int c = 0; c < 3; ++c) map.at(x, y, c) = 30.0f;
  const auto file = dir.path() / "sky.exr";
  writeExr(file, map);
  return file.string();
}

PathTracerSettings radiometrySettings(bool skyMap, int spp, uint64_t seed) {
  PathTracerSettings st;
  st.spp = spp;
  st.seed = seed;
  st.maxBounces = skyMap ? 4 : 3;
  st.maxDiffuseBounces = st.maxBounces;
  st.maxGlossyBounces = skyMap ? 2 : 0;
  return st;
}

ImageF render(const Scene& s, const PathTracerSettings& st) {
  EmbreeDevice dev;
  const EmbreeScene es(dev, s);
  const LightSet lights(s.lights);
  const TextureCache tex(s);
  return renderPathTraced(es, lights, tex, st);
}

Vec3d meanOf(const ImageF& img) {
  Vec3d m = Vec3d::Zero();
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < 3; ++c) m[c] += img.at(x, y, c);
  return m / (double(img.width) * img.height);
}

double mse(const ImageF& a, const ImageF& b) {
  double s = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) s += double(a.pixels[i] - b.pixels[i]) * (a.pixels[i] - b.pixels[i]);
  return s / a.pixels.size();
}

}  // namespace

TEST(Radiometry, MeanImageOfTheConstantSkySceneIsUnchanged) {
  const Vec3d mean = meanOf(render(radiometryScene(""), radiometrySettings(false, 8192, 0)));
  const Vec3d before(kConstMeanR, kConstMeanG, kConstMeanB);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean[c] / before[c], 1.0, 0.003) << "channel " << c << ": " << mean.transpose();
}

TEST(Radiometry, MeanImageOfTheSkyMapSceneIsUnchanged) {
  const TempDir dir;
  const Vec3d mean = meanOf(render(radiometryScene(writeSkyMap(dir)), radiometrySettings(true, 8192, 0)));
  const Vec3d before(kMapMeanR, kMapMeanG, kMapMeanB);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean[c] / before[c], 1.0, 0.003) << "channel " << c << ": " << mean.transpose();
}

TEST(Radiometry, NoiseAtSixteenSamples) {
  // Deterministic (fixed seeds): the MSE of 16 spp against a 4096-spp reference of another seed.
  const TempDir dir;
  for (const std::string& map : {std::string(), writeSkyMap(dir)}) {
    const Scene s = radiometryScene(map);
    const ImageF ref = render(s, radiometrySettings(!map.empty(), 4096, 99));
    const double e = mse(render(s, radiometrySettings(!map.empty(), 16, 1)), ref);
    std::printf("%s sky: MSE at 16 spp %.6g\n", map.empty() ? "constant" : "map", e);
    EXPECT_LT(e, map.empty() ? kConstMse16 : kMapMse16);
  }
}

}  // namespace binsynth
