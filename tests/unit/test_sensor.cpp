// Sensor models: on a rendered flat plane at 300, 500 and 800 mm the depth noise and the share of
// lost pixels are those the model states (within 10 %), the ideal sensor changes nothing, the
// same stream gives the same bytes, and stereo loses what its second view cannot see.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>

#include "render/embree_scene.h"
#include "render/ground_truth.h"
#include "sensor/sensor_model.h"
#include "test_scenes.h"

namespace binsynth {
namespace {

struct Rendered {
  Scene scene;
  GroundTruth gt;
};

// A plane facing the camera (tilted about y by tiltDeg) filling the view at distance d.
Rendered plane(double d, double tiltDeg, float albedo, PinholeIntrinsics k = test::smallIntrinsics(200, 150, 180)) {
  Rendered r;
  r.scene = test::emptySceneAtOrigin(k);
  Material m;
  m.baseColor = Vec3f::Constant(albedo);
  const int mat = r.scene.addMaterial(m);
  const int model = test::addModel(r.scene, makePlane(20 * d, 20 * d));
  r.scene.addInstance("plane", model, test::pose(Vec3d(0, 0, d), 180 + tiltDeg, Vec3d::UnitY()), mat, 1);
  EmbreeDevice dev;
  EmbreeScene es(dev, r.scene);
  r.gt = renderGroundTruth(es);
  return r;
}

struct Stats {
  double sigma = 0, invalid = 0;
  double predictedSigma = 0, predictedInvalid = 0;  // from each pixel's exact depth and incidence
};

// Over the central 40 x 40 pixels (window 0: the whole image): the measured sigma and lost share,
// and what the model predicts for the same pixels (the RMS of their own sigmas; the share whose
// exact depth is out of range).
Stats measure(const DepthSensorModel& m, const Rendered& r, int window = 40, uint64_t seed = 1) {
  Rng rng(seed);
  const ImageF noisy = sensorDepth(m, r.scene, r.gt, nullptr, rng);
  const PinholeIntrinsics& k = r.scene.camera.intrinsics;
  double s2 = 0, p2 = 0;
  int n = 0, lost = 0, total = 0, outOfRange = 0;
  for (size_t i = 0; i < noisy.pixels.size(); ++i) {
    const int x = static_cast<int>(i % r.gt.width), y = static_cast<int>(i / r.gt.width);
    if (window > 0 && (std::abs(x - r.gt.width / 2) >= window / 2 || std::abs(y - r.gt.height / 2) >= window / 2)) continue;
    const double z = r.gt.depth[i];
    if (!(z > 0)) continue;
    ++total;
    outOfRange += z < m.minRangeMm || z > m.maxRangeMm;
    if (noisy.pixels[i] == 0) {
      ++lost;
      continue;
    }
    const double e = noisy.pixels[i] - z;
    const double cosT = std::abs(k.camRayThrough(x, y).normalized().dot(r.gt.normal[i].cast<double>().normalized()));
    const double sp = axialSigmaMm(m, z, std::acos(std::min(1.0, cosT)), 0.5 * (k.fx + k.fy));
    s2 += e * e, p2 += sp * sp, ++n;
  }
  Stats st;
  st.sigma = n ? std::sqrt(s2 / n) : 0.0, st.predictedSigma = n ? std::sqrt(p2 / n) : 0.0;
  st.invalid = double(lost) / std::max(1, total), st.predictedInvalid = double(outOfRange) / std::max(1, total);
  return st;
}

TEST(Sensor, AxialNoiseOnAPlaneMatchesTheModel) {
  for (const char* name : {"azure_kinect_wfov", "azure_kinect_nfov", "realsense_d435"}) {
    DepthSensorModel m = sensorPreset(name).depth;
    m.quantumMm = 0;       // rounding adds q^2 / 12: checked on its own below
    m.lateralSigmaPx = 0;  // a flat plane has no edge to make ragged
    for (const double d : {300.0, 500.0, 800.0}) {
      for (const double tilt : {0.0, 50.0}) {
        const Stats st = measure(m, plane(d, tilt, 0.5f));
        EXPECT_NEAR(st.invalid, st.predictedInvalid, 0.1 * std::max(0.05, st.predictedInvalid)) << name << " at " << d << " mm, tilt " << tilt;
        if (st.predictedInvalid > 0.99) continue;  // out of range (NFOV at 300 mm): nothing to measure
        EXPECT_NEAR(st.sigma, st.predictedSigma, 0.1 * st.predictedSigma) << name << " at " << d << " mm, tilt " << tilt;
      }
    }
  }
  // The predictions are the presets' documented values (docs/sensors.md).
  const DepthSensorModel kinect = sensorPreset("azure_kinect_wfov").depth, d435 = sensorPreset("realsense_d435").depth;
  EXPECT_NEAR(axialSigmaMm(kinect, 300, 0, 600), 1.0, 1e-9);
  EXPECT_NEAR(axialSigmaMm(kinect, 1000, 0, 600), 1.294, 1e-9);
  EXPECT_NEAR(axialSigmaMm(d435, 500, 0, 600), 0.6667, 1e-4);
  EXPECT_EQ(measure(sensorPreset("azure_kinect_nfov").depth, plane(300, 0, 0.5f)).invalid, 1.0);  // below NFOV's 500 mm
}

TEST(Sensor, LostPixelsFollowTheModel) {
  DepthSensorModel m = sensorPreset("azure_kinect_wfov").depth;
  // A surface of half the dark threshold's albedo loses half its pixels.
  EXPECT_NEAR(measure(m, plane(500, 0, float(m.darkAlbedo / 2)), 0).invalid, 0.5, 0.05);
  // Steeper than max_incidence_deg: nothing comes back (the plane's centre is at 85 degrees).
  EXPECT_GT(measure(m, plane(500, 85, 0.5f)).invalid, 0.95);
  // A mirror-like metal loses specular_loss of its pixels.
  Rendered metal = plane(500, 0, 0.8f);
  metal.scene.materials.back().metallic = 1, metal.scene.materials.back().roughness = 0.1f;
  EXPECT_NEAR(measure(m, metal, 0).invalid, m.specularLoss, 0.1 * m.specularLoss);
  // Quantisation: whole millimetres.
  Rng rng(3);
  const ImageF q = sensorDepth(sensorPreset("azure_kinect_wfov").depth, metal.scene, plane(500, 0, 0.5f).gt, nullptr, rng);
  for (float v : q.pixels) EXPECT_EQ(v, std::round(v));
}

TEST(Sensor, IdealChangesNothingAndStreamsRepeat) {
  const Rendered r = plane(400, 20, 0.5f);
  Rng a(1);
  EXPECT_EQ(sensorDepth(sensorPreset("ideal").depth, r.scene, r.gt, nullptr, a).pixels, cleanDepth(r.gt).pixels);
  ImageF img(32, 16, 3, 0.25f), same = img;
  applyRgbSensor(sensorPreset("ideal").rgb, img, a);
  EXPECT_EQ(img.pixels, same.pixels);
  const DepthSensorModel m = sensorPreset("azure_kinect_nfov").depth;
  Rng s1(9), s2(9), s3(10);
  EXPECT_EQ(sensorDepth(m, r.scene, r.gt, nullptr, s1).pixels, sensorDepth(m, r.scene, r.gt, nullptr, s2).pixels);
  EXPECT_NE(sensorDepth(m, r.scene, r.gt, nullptr, s3).pixels, cleanDepth(r.gt).pixels);
}

TEST(Sensor, ShotNoiseGrowsWithTheSignal) {
  RgbSensorModel m;
  m.enabled = true, m.fullWellElectrons = 1000, m.readNoise = 0.01;
  for (const float v : {0.05f, 0.5f}) {
    ImageF img(200, 200, 3, v);
    Rng rng(2);
    applyRgbSensor(m, img, rng);
    double s2 = 0;
    for (float x : img.pixels) s2 += (x - v) * (x - v);
    const double expected = std::sqrt(v / m.fullWellElectrons + m.readNoise * m.readNoise);
    EXPECT_NEAR(std::sqrt(s2 / img.pixels.size()), expected, 0.05 * expected) << v;
  }
}

TEST(Sensor, StereoLosesWhatTheSecondViewCannotSee) {
  const PinholeIntrinsics k = test::smallIntrinsics(200, 150, 180);
  Scene s = test::emptySceneAtOrigin(k);
  const int wall = test::addModel(s, makePlane(4000, 4000)), box = test::addModel(s, makeBox(Vec3d(40, 40, 40)));
  s.addInstance("wall", wall, test::pose(Vec3d(0, 0, 600), 180, Vec3d::UnitY()), 0, 1);
  s.addInstance("box", box, test::pose(Vec3d(0, 0, 350)), 0, 2);
  EmbreeDevice dev;
  EmbreeScene es(dev, s);
  const GroundTruth gt = renderGroundTruth(es);
  DepthSensorModel m = sensorPreset("realsense_d435").depth;
  m.darkAlbedo = 0, m.flyingPixelProbability = 0, m.lateralSigmaPx = 0;
  Rng r1(1), r2(1);
  const ImageF with = sensorDepth(m, s, gt, &es, r1);
  m.projectorShadow = false;
  const ImageF without = sensorDepth(m, s, gt, &es, r2);
  // The shadow: wall pixels lost beside the box on the side away from the second view (which is
  // at +x): a wall point left of the box sees (50, 0, 0) through it.
  int lost = 0, wrongSide = 0;
  for (int y = 0; y < gt.height; ++y)
    for (int x = 0; x < gt.width; ++x) {
      const size_t i = gt.index(x, y);
      if (gt.instance[i] != 0 || without.pixels[i] == 0 || with.pixels[i] != 0) continue;
      ++lost;
      wrongSide += x > k.cx;
    }
  // The box's shadow on the wall, seen from the camera: about B (600 - 350) / 350 * f / 600 px wide.
  const double widthPx = 50.0 * (600 - 350) / 350 * 180 / 600;
  EXPECT_GT(lost, 0.5 * widthPx * 40 * 180 / 350);
  EXPECT_EQ(wrongSide, 0);
}

}  // namespace
}  // namespace binsynth

namespace binsynth {

TEST(Sensor, SameBytesOnOneAndTwoThreads) {
  // Every effect on (lateral shifts, losses, flying pixels, shadow packets, RGB noise).
  const PinholeIntrinsics k = test::smallIntrinsics(200, 150, 180);
  Scene s = test::emptySceneAtOrigin(k);
  const int wall = test::addModel(s, makePlane(4000, 4000)), box = test::addModel(s, makeBox(Vec3d(40, 40, 40)));
  s.addInstance("wall", wall, test::pose(Vec3d(0, 0, 600), 180, Vec3d::UnitY()), 0, 1);
  s.addInstance("box", box, test::pose(Vec3d(10, -5, 350), 30, Vec3d(1, 1, 0)), 0, 2);
  EmbreeDevice dev;
  EmbreeScene es(dev, s);
  const GroundTruth gt = renderGroundTruth(es);
  const SensorModel m = sensorPreset("realsense_d435");
  auto run = [&](int threads) {
    tbb::task_arena arena(threads);
    std::pair<ImageF, ImageF> out;
    arena.execute([&] {
      Rng rng(42);
      out.first = ImageF(gt.width, gt.height, 3, 0.2f);
      applyRgbSensor(m.rgb, out.first, rng);
      out.second = sensorDepth(m.depth, s, gt, &es, rng);
    });
    return out;
  };
  const auto one = run(1), two = run(2);
  EXPECT_EQ(one.first.pixels, two.first.pixels);
  EXPECT_EQ(one.second.pixels, two.second.pixels);
  int valid = 0;
  for (float d : one.second.pixels) valid += d > 0;
  EXPECT_GT(valid, gt.width * gt.height / 2);
}

}  // namespace binsynth
