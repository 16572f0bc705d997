// Lens distortion (scene/lens_distortion): the model's values, its inverse and where it is
// one-to-one; ground truth through a distorted lens (rays, masks, hull-restricted amodal masks).
#include <gtest/gtest.h>

#include <cmath>

#include "dataset/gt_info.h"
#include "render/ground_truth.h"
#include "render/screen_bounds.h"
#include "test_scenes.h"

namespace binsynth {
using namespace test;

namespace {
LensDistortion lens(std::array<double, 8> c) { return LensDistortion(c); }

GroundTruth render(const Scene& s) {
  EmbreeDevice dev;
  EmbreeScene es(dev, s);
  return renderGroundTruth(es, GroundTruthOptions{});
}

const std::array<double, 8> kBarrel{-0.28, 0.09, 0.01, -0.006, 0.01, 0, 0, 0};
}  // namespace

TEST(LensDistortion, KnownValuesAndInverse) {
  // Radial only: r_d = r (1 + k1 r^2); with k1 = -0.2 the point (0.5, 0) lands at 0.475.
  EXPECT_NEAR(lens({-0.2, 0, 0, 0, 0, 0, 0, 0}).distort({0.5, 0}).x(), 0.475, 1e-15);
  // Tangential: x_d = x + 2 p1 x y + p2 (r^2 + 2 x^2), y_d = y + p1 (r^2 + 2 y^2) + 2 p2 x y.
  const Vec2d t = lens({0, 0, 0.01, 0.02, 0, 0, 0, 0}).distort({0.3, -0.4});
  EXPECT_NEAR(t.x(), 0.3 + 2 * 0.01 * 0.3 * -0.4 + 0.02 * (0.25 + 2 * 0.09), 1e-15);
  EXPECT_NEAR(t.y(), -0.4 + 0.01 * (0.25 + 2 * 0.16) + 2 * 0.02 * 0.3 * -0.4, 1e-15);
  // Rational: the factor is (1 + k1 r^2) / (1 + k4 r^2).
  EXPECT_NEAR(lens({0.1, 0, 0, 0, 0, 0.3, 0, 0}).distort({0, 0.5}).y(), 0.5 * 1.025 / 1.075, 1e-15);
  for (const auto& c : {kBarrel, std::array<double, 8>{0.15, -0.02, 0, 0, 0, 0, 0, 0}, std::array<double, 8>{0.4, -1.2, 0.002, 0.001, 0.6, 0.3, -1.0, 0.5}}) {
    const LensDistortion d(c);
    double worst = 0;
    for (double x = -0.8; x <= 0.8; x += 0.05)
      for (double y = -0.6; y <= 0.6; y += 0.05) {
        if (!d.undistortedInDomain({x, y})) continue;
        worst = std::max(worst, (d.undistort(d.distort({x, y})) - Vec2d(x, y)).norm());
      }
    EXPECT_LT(worst, 1e-10) << c[0];
  }
}

TEST(LensDistortion, OneToOneUpToWhereTheRadialMapTurns) {
  // r (1 - 0.4 r^2) grows until 1 - 1.2 r^2 = 0: r = 0.9129, r_d = 0.6086.
  const LensDistortion d = lens({-0.4, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_NEAR(d.validRadius(), std::sqrt(1 / 1.2), 2e-3);
  EXPECT_NEAR(d.validDistortedRadius(), std::sqrt(1 / 1.2) * (1 - 0.4 / 1.2), 1e-3);
  EXPECT_TRUE(d.distortedInDomain({0.6, 0}));
  EXPECT_FALSE(d.distortedInDomain({0.62, 0}));  // no undistorted point maps there
  EXPECT_GT(lens({-0.1, 0.02, 0, 0, 0, 0, 0, 0}).validRadius(), 9.9);  // monotone everywhere
  EXPECT_FALSE(LensDistortion().any());
}

TEST(LensDistortion, BoxCornersLandOnTheMaskEdgesWhereTheLensPutsThem) {
  PinholeIntrinsics k = smallIntrinsics(200, 150, 180);
  k.distortion = LensDistortion(kBarrel);
  Scene s = emptySceneAtOrigin(k);
  const Vec3d size(30, 20, 12);
  const int m = addModel(s, makeBox(size));
  const Rigid3d camFromBox = pose({-95, -60, 260}, 37, {0.3, 1, 0.5});  // near the top-left corner, where the bend is largest
  s.addInstance("box", m, camFromBox, 0);
  const GroundTruth gt = render(s);
  const ImageU8 mask = visibleMaskImage(gt, 0);
  double moved = 0;
  for (int c = 0; c < 8; ++c) {
    const Vec3d p = camFromBox * Vec3d((c & 1 ? 0.5 : -0.5) * size.x(), (c & 2 ? 0.5 : -0.5) * size.y(), (c & 4 ? 0.5 : -0.5) * size.z());
    const Vec2d uv = k.project(p);
    moved = std::max(moved, (uv - Vec2d(k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy)).norm());
    double best = 1e9;
    for (int y = 0; y < gt.height; ++y)
      for (int x = 0; x < gt.width; ++x)
        if (mask.at(x, y)) best = std::min(best, std::hypot(std::max(0.0, std::abs(x - uv.x()) - 0.5), std::max(0.0, std::abs(y - uv.y()) - 0.5)));
    EXPECT_LE(best, 1.0) << "corner " << c;
  }
  EXPECT_GT(moved, 4.0) << "the lens must move the corners for this test to mean anything";
  // The rays the pass keeps for later stages are the lens's.
  ASSERT_EQ(gt.rayXY.size(), size_t(gt.width) * gt.height);
  for (int y = 0; y < gt.height; y += 7)
    for (int x = 0; x < gt.width; x += 5) EXPECT_LT((gt.camRay(k, x, y) - k.camRayThrough(x, y)).norm(), 1e-6);
  // The hull-restricted amodal mask misses nothing the full primary pass sees.
  int64_t primary = 0;
  for (int32_t id : gt.instance) primary += id == 0;
  EXPECT_EQ(gt.amodal[0].pxCountInImage, primary);
  EXPECT_GT(primary, 100);
}

TEST(LensDistortion, ProjectedHullHoldsTheBentEdges) {
  // Through a lens the box's straight edges bend: the hull that limits amodal tracing must hold
  // every point of them, not only the corners.
  PinholeIntrinsics k = smallIntrinsics(200, 150, 180);
  k.distortion = LensDistortion(kBarrel);
  Aabb3d box;
  box.extend({-45, -30, -6});
  box.extend({45, 30, 6});
  const Rigid3d camFromBox = pose({-60, -40, 240}, 8, {0.3, 1, 0.5});
  const Polygon2 hull = projectedHull(box, camFromBox, k);
  ASSERT_GE(hull.size(), 3u);
  double worst = -1e9;  // the largest distance of an edge point outside the hull (px)
  for (int a = 0; a < 8; ++a)
    for (int b = a + 1; b < 8; ++b) {
      if (__builtin_popcount(a ^ b) != 1) continue;  // the 12 edges join corners differing in one axis
      for (int i = 0; i <= 200; ++i) {
        const Vec2d uv = k.project(camFromBox * (box.corner(a) + (box.corner(b) - box.corner(a)) * (i / 200.0)));
        double inside = 1e9;  // counter-clockwise hull: the smallest signed distance to its edges
        for (size_t e = 0; e < hull.size(); ++e) {
          const Vec2d p = hull[e], q = hull[(e + 1) % hull.size()], d = (q - p).normalized();
          inside = std::min(inside, d.x() * (uv.y() - p.y()) - d.y() * (uv.x() - p.x()));
        }
        worst = std::max(worst, -inside);
      }
    }
  EXPECT_LT(worst, 0.05);
}

TEST(LensDistortion, FlatPlaneKeepsItsDepthAndTruncatedCountsMatchTheEnlargedCanvas) {
  PinholeIntrinsics k = smallIntrinsics();
  k.distortion = lens({-0.1, 0.02, 0.003, -0.002, 0, 0, 0, 0});
  {
    Scene s = emptySceneAtOrigin(k);
    s.addInstance("plane", addModel(s, makePlane(5000, 5000)), pose({0, 0, 400}, 180, Vec3d::UnitX()), 0);
    const GroundTruth gt = render(s);
    double worst = 0;
    for (float d : gt.depth) worst = std::max(worst, std::abs(double(d) - 400));
    EXPECT_LT(worst, 1e-3);  // a lens bends rays, not depths of a plane facing the camera
  }
  Scene s = emptySceneAtOrigin(k);
  const int box = addModel(s, makeBox({60, 40, 20}));
  s.addInstance("cut", box, pose({-140, -100, 260}, 25, {0.2, 0.4, 1}), 0);
  const GroundTruth gt = render(s);
  const InstanceGtInfo info = computeGtInfo(gt, 0);
  EXPECT_LT(gt.amodal[0].pxCountInImage, info.pxCountAll) << "the object must be truncated for this test";
  EXPECT_EQ(info.pxCountAll, pixelsOnThreeTimesCanvas(s, 0));  // the same lens about the same principal point
}

}  // namespace binsynth
