#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>

#include "dataset/gt_info.h"
#include "render/ground_truth.h"
#include "test_scenes.h"

namespace binsynth {
using namespace test;

namespace {
GroundTruth render(const Scene& s, bool unionVisible = false) {
  EmbreeDevice dev;
  EmbreeScene es(dev, s);
  GroundTruthOptions o;
  o.unionVisible = unionVisible;
  return renderGroundTruth(es, o);
}
}  // namespace

TEST(GroundTruth, PlaneAtKnownZHasExactDepthEverywhere) {
  for (double z : {123.456, 300.0, 1750.25}) {
    Scene s = emptySceneAtOrigin(smallIntrinsics());
    // A plane facing the camera at camera z, seen from a tilted world frame to exercise the
    // world->camera rotation.
    s.camera.worldFromCam = pose({10, -20, 5}, 33, {1, 2, 3});
    const int m = addModel(s, makePlane(100 * z, 100 * z));
    Rigid3d camFromPlane = pose({0, 0, z}, 180, Vec3d::UnitX());  // plane normal faces the camera
    s.addInstance("plane", m, s.camera.worldFromCam * camFromPlane, 0);
    const GroundTruth gt = render(s);
    double worst = 0;
    for (float d : gt.depth) worst = std::max(worst, std::abs(double(d) - z));
    EXPECT_LT(worst, 1e-3) << "z = " << z;
  }
}

TEST(GroundTruth, ProjectedBoxCornersLieOnMaskEdges) {
  Scene s = emptySceneAtOrigin(smallIntrinsics(200, 150, 180));
  const Vec3d size(40, 25, 12);
  const int m = addModel(s, makeBox(size));
  const Rigid3d camFromBox = pose({6, -4, 260}, 37, {0.3, 1, 0.5});
  s.addInstance("box", m, camFromBox, 0);
  const GroundTruth gt = render(s);
  const ImageU8 mask = visibleMaskImage(gt, 0);
  const PinholeIntrinsics& k = s.camera.intrinsics;
  double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
  for (int c = 0; c < 8; ++c) {
    const Vec3d corner((c & 1 ? 0.5 : -0.5) * size.x(), (c & 2 ? 0.5 : -0.5) * size.y(), (c & 4 ? 0.5 : -0.5) * size.z());
    const Vec2d uv = k.project(camFromBox * corner);
    umin = std::min(umin, uv.x()), umax = std::max(umax, uv.x());
    vmin = std::min(vmin, uv.y()), vmax = std::max(vmax, uv.y());
    // Every projected corner is within one pixel of the mask's edge (the boundary of the union
    // of its pixel squares, pixel (x, y) covering [x - 0.5, x + 0.5] x [y - 0.5, y + 0.5]).
    double best = 1e9;
    for (int y = 0; y < gt.height; ++y)
      for (int x = 0; x < gt.width; ++x)
        if (mask.at(x, y)) {
          const double dx = std::max(0.0, std::abs(x - uv.x()) - 0.5), dy = std::max(0.0, std::abs(y - uv.y()) - 0.5);
          best = std::min(best, std::hypot(dx, dy));
        }
    EXPECT_LE(best, 1.0) << "corner " << c;
  }
  const InstanceGtInfo info = computeGtInfo(gt, 0);
  // The mask's pixel extent matches the projected corners' extent to within a pixel.
  EXPECT_NEAR(info.bboxVisib.x - 0.5, umin, 1.0);
  EXPECT_NEAR(info.bboxVisib.x + info.bboxVisib.w + 0.5, umax, 1.0);
  EXPECT_NEAR(info.bboxVisib.y - 0.5, vmin, 1.0);
  EXPECT_NEAR(info.bboxVisib.y + info.bboxVisib.h + 0.5, vmax, 1.0);
}

// Three overlapping boxes in front of a back plane.
static Scene clutterScene() {
  Scene s = emptySceneAtOrigin(smallIntrinsics());
  const int box = addModel(s, makeBox({40, 30, 20}));
  const int plane = addModel(s, makePlane(2000, 2000));
  s.addInstance("back", plane, pose({0, 0, 400}, 180, Vec3d::UnitX()), 0).annotated = false;
  s.addInstance("far", box, pose({5, 3, 320}, 20, {1, 1, 0}), 0);
  s.addInstance("mid", box, pose({-8, 0, 290}, -35, {0, 1, 1}), 0);
  s.addInstance("near", box, pose({10, -6, 250}, 60, {1, 0, 1}), 0);
  return s;
}

TEST(GroundTruth, VisibleMasksPartitionCoveredPixels) {
  const Scene s = clutterScene();
  const GroundTruth gt = render(s);
  int64_t covered = 0, sumVisible = 0;
  for (size_t p = 0; p < gt.depth.size(); ++p) covered += gt.depth[p] > 0;
  std::vector<ImageU8> masks;
  for (size_t i = 0; i < s.instances.size(); ++i) masks.push_back(visibleMaskImage(gt, static_cast<int>(i)));
  for (size_t p = 0; p < gt.depth.size(); ++p) {
    int owners = 0;
    for (const auto& m : masks) owners += m.pixels[p] ? 1 : 0;
    EXPECT_EQ(owners, gt.depth[p] > 0 ? 1 : 0) << "pixel " << p;
    sumVisible += owners;
  }
  EXPECT_EQ(sumVisible, covered);
  EXPECT_GT(covered, 0);
}

TEST(GroundTruth, AmodalContainsVisibleWithoutForcing) {
  const Scene s = clutterScene();
  const GroundTruth gt = render(s, /*unionVisible=*/false);
  for (int i = 1; i < 4; ++i) {
    const ImageU8 vis = visibleMaskImage(gt, i), am = amodalMaskImage(gt, i);
    int64_t missing = 0, visible = 0, amodal = 0;
    for (size_t p = 0; p < vis.pixels.size(); ++p) {
      missing += vis.pixels[p] && !am.pixels[p];
      visible += vis.pixels[p] != 0;
      amodal += am.pixels[p] != 0;
    }
    EXPECT_EQ(missing, 0) << "instance " << i;
    EXPECT_GT(visible, 0);
    if (i < 3) {
      EXPECT_GT(amodal, visible) << "instance " << i << " should be partly occluded";
    }
  }
}

TEST(GroundTruth, OccludedAmodalEqualsMaskRenderedAlone) {
  const Scene s = clutterScene();
  const GroundTruth gt = render(s, false);
  for (int i = 1; i < 3; ++i) {
    Scene alone = emptySceneAtOrigin(s.camera.intrinsics);
    alone.models = s.models;
    alone.addInstance("alone", s.instances[i].modelIndex, s.instances[i].worldFromModel, 0);
    const GroundTruth gtAlone = render(alone, false);
    const ImageU8 expected = visibleMaskImage(gtAlone, 0), actual = amodalMaskImage(gt, i);
    int64_t diff = 0;
    for (size_t p = 0; p < expected.pixels.size(); ++p) diff += expected.pixels[p] != actual.pixels[p];
    EXPECT_EQ(diff, 0) << "instance " << i;
  }
}

TEST(GroundTruth, TruncatedObjectCountsOffImagePixelsLikeEnlargedCanvas) {
  const PinholeIntrinsics k = smallIntrinsics();
  Scene s = emptySceneAtOrigin(k);
  const int box = addModel(s, makeBox({60, 40, 20}));
  // Straddles the left and top image borders.
  s.addInstance("cut", box, pose({-140, -100, 260}, 25, {0.2, 0.4, 1}), 0);
  const GroundTruth gt = render(s);
  const InstanceGtInfo info = computeGtInfo(gt, 0);
  EXPECT_LT(gt.amodal[0].pxCountInImage, info.pxCountAll) << "the object must be truncated for this test";
  EXPECT_GT(gt.amodal[0].pxCountInImage, 0);

  const int64_t count = pixelsOnThreeTimesCanvas(s, 0);
  EXPECT_EQ(info.pxCountAll, count);
  // bbox_obj is the unclipped 3x-canvas box, so it starts left of and above the image.
  EXPECT_LT(info.bboxObj.x, 0);
  EXPECT_LT(info.bboxObj.y, 0);
  EXPECT_NEAR(info.visibFract, double(info.pxCountVisib) / double(count), 1e-12);
}

TEST(GroundTruth, FullyOccludedInstanceHasMinusOneBoxes) {
  Scene s = emptySceneAtOrigin(smallIntrinsics());
  const int box = addModel(s, makeBox({20, 20, 20}));
  const int wall = addModel(s, makeBox({400, 400, 5}));
  s.addInstance("wall", wall, pose({0, 0, 200}), 0).annotated = false;
  s.addInstance("hidden", box, pose({0, 0, 260}), 0);
  const GroundTruth gt = render(s);
  const InstanceGtInfo info = computeGtInfo(gt, 1);
  EXPECT_GT(info.pxCountAll, 0);
  EXPECT_EQ(info.pxCountVisib, 0);
  EXPECT_EQ(info.bboxObj.array(), (std::array<int, 4>{-1, -1, -1, -1}));
  EXPECT_EQ(info.bboxVisib.array(), (std::array<int, 4>{-1, -1, -1, -1}));
  EXPECT_EQ(info.visibFract, 0.0);
}

TEST(GroundTruth, OnePassStatisticsEqualPerInstanceOnes) {
  const Scene s = clutterScene();
  const GroundTruth gt = render(s, true);
  const std::vector<VisibleMask> visible = exactVisibleMasks(gt);
  const std::vector<InstanceGtInfo> all = computeAllGtInfo(gt, visible);
  ASSERT_EQ(all.size(), s.instances.size());
  for (int i = 0; i < static_cast<int>(all.size()); ++i) {
    const InstanceGtInfo one = computeGtInfo(gt, i);
    EXPECT_EQ(all[i].bboxObj.array(), one.bboxObj.array());
    EXPECT_EQ(all[i].bboxVisib.array(), one.bboxVisib.array());
    EXPECT_EQ(all[i].pxCountAll, one.pxCountAll);
    EXPECT_EQ(all[i].pxCountValid, one.pxCountValid);
    EXPECT_EQ(all[i].pxCountVisib, one.pxCountVisib);
    EXPECT_EQ(all[i].visibFract, one.visibFract);
    EXPECT_EQ(visibleMaskImage(visible[i], gt.width, gt.height).pixels, visibleMaskImage(gt, i).pixels);
  }
}

TEST(GroundTruth, SameBuffersOnOneAndTwoThreads) {
  const Scene s = clutterScene();
  GroundTruth a, b;
  tbb::task_arena(1).execute([&] { a = render(s); });
  tbb::task_arena(2).execute([&] { b = render(s); });
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.instance, b.instance);
  ASSERT_EQ(a.amodal.size(), b.amodal.size());
  for (size_t i = 0; i < a.amodal.size(); ++i) EXPECT_EQ(a.amodal[i].covered, b.amodal[i].covered);
  for (size_t p = 0; p < a.normal.size(); ++p) ASSERT_EQ(a.normal[p], b.normal[p]);
}

}  // namespace binsynth
