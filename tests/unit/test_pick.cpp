// Pick labels on analytic piles: boxes placed by hand in binsynth's bin, every answer known.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>

#include "assets/primitives.h"
#include "core/graph_layers.h"
#include "jobs/pick_labels.h"

namespace binsynth {
namespace {

struct Pile {
  Scene scene;
  BinSpec bin;
  EmbreeDevice device;
  std::unique_ptr<EmbreeScene> bvh;
  PickScene pick;

  Pile() {
    bin.innerSize = {200, 150, 80};
    bin.wall = 6;
    Model b;
    b.parts.push_back({makeBin(bin.innerSize, bin.wall), -1});
    scene.models.push_back(std::make_shared<const Model>(b));
    Model f;
    f.parts.push_back({makePlane(4000, 3000), -1});
    scene.models.push_back(std::make_shared<const Model>(f));
    scene.addMaterial(Material{});
    scene.addInstance("bin", 0, Rigid3d::Identity(), 0).annotated = false;
    Rigid3d floor = Rigid3d::Identity();
    floor.translation().z() = -bin.wall;
    scene.addInstance("floor", 1, floor, 0).annotated = false;
    pick.surfaces = {nullptr, nullptr};
  }
  // A box of `size` centred at `centre`, turned by `R`; returns its instance index.
  int add(const Vec3d& size, const Vec3d& centre, const Mat3d& R = Mat3d::Identity()) {
    Model m;
    m.parts.push_back({makeBox(size), -1});
    scene.models.push_back(std::make_shared<const Model>(m));
    Rigid3d pose = Rigid3d::Identity();
    pose.linear() = R;
    pose.translation() = centre;
    scene.addInstance("part", static_cast<int>(scene.models.size()) - 1, pose, 0, 1);
    pick.surfaces.push_back(makePartSurface(*scene.models.back()));
    return static_cast<int>(scene.instances.size()) - 1;
  }
  const PickScene& ready() {
    bvh = std::make_unique<EmbreeScene>(device, scene);
    pick.scene = &scene;
    pick.bin = bin;
    pick.bvh = bvh.get();
    return pick;
  }
};

Mat3d aboutY(double deg) { return Eigen::AngleAxisd(deg * M_PI / 180, Vec3d::UnitY()).toRotationMatrix(); }

TEST(Pick, PlateOnPlateAndThreeStacked) {
  Pile p;
  const int a = p.add({40, 30, 5}, {0, 0, 2.5}), b = p.add({30, 20, 5}, {3, 2, 7.5}), c = p.add({20, 10, 5}, {4, 2, 12.5});
  const int lone = p.add({20, 20, 5}, {-70, 40, 2.5});
  const std::vector<PartPick> r = pickScene(p.ready(), PickConfig{});
  EXPECT_TRUE(r[a].onBin);
  EXPECT_TRUE(r[a].restsOn.empty());
  EXPECT_EQ(r[b].restsOn, std::vector<int>{a});
  EXPECT_FALSE(r[b].onBin);
  EXPECT_EQ(r[c].restsOn, std::vector<int>{b});
  EXPECT_FALSE(r[a].free);
  EXPECT_FALSE(r[b].free);
  EXPECT_TRUE(r[c].free);
  EXPECT_EQ(r[a].layer, 2);
  EXPECT_EQ(r[b].layer, 1);
  EXPECT_EQ(r[c].layer, 0);
  EXPECT_TRUE(r[lone].free);
  EXPECT_EQ(r[lone].layer, 0);
  EXPECT_FALSE(r[a].onFloor);
}

// A plate leaning on an upright block touches its vertical side: a contact, but outside the
// friction cone of vertical, so the plate rests on the bin only and the block stays free.
TEST(Pick, LeaningOnASideIsNoSupport) {
  Pile p;
  const int block = p.add({20, 40, 60}, {50, 0, 30});
  // The plate's top edge against the block's -x side (x = 40), its bottom edge on the bin floor.
  const double tilt = 30, len = 50, t = 4;
  const Mat3d R = aboutY(tilt);  // its long axis x turned 30 deg up from the floor
  const Vec3d axis = R * Vec3d::UnitX(), thick = R * Vec3d::UnitZ();
  // Place it so that its lowest corner is on the floor and its highest corner at x = 40.
  Vec3d centre = Vec3d::Zero();
  double lowest = 1e9, right = -1e9;
  for (int i = 0; i < 4; ++i) {
    const Vec3d corner = ((i & 1) ? 0.5 : -0.5) * len * axis + ((i & 2) ? 0.5 : -0.5) * t * thick;
    lowest = std::min(lowest, corner.z());
    right = std::max(right, corner.x());
  }
  centre = Vec3d(40 - right - 0.05, 0, -lowest + 0.05);
  const int plate = p.add({len, 30, t}, centre, R);
  const std::vector<PartPick> r = pickScene(p.ready(), PickConfig{});
  EXPECT_TRUE(r[plate].onBin);
  EXPECT_TRUE(r[plate].restsOn.empty());
  EXPECT_TRUE(r[block].free);
  EXPECT_TRUE(r[block].onBin);
}

TEST(Pick, SuctionSealsOnAFaceNotAcrossAnEdgeNorBesideANeighbour) {
  Pile p;
  const int box = p.add({60, 40, 10}, {0, 0, 5});
  const int tall = p.add({20, 40, 40}, {45, 0, 20});  // 5 mm beside the box's +x face, 30 mm taller
  const PickScene& s = p.ready();
  PickConfig c;
  c.suction.diameterMm = 10;
  EXPECT_DOUBLE_EQ(suctionSeal(s, box, {-10, 0, 10}, {0, 0, 1}, c), 1.0);        // flat face
  EXPECT_EQ(suctionSeal(s, box, {-27, 0, 10}, {0, 0, 1}, c), 0.0);                // the rim over the -x edge
  EXPECT_EQ(suctionSeal(s, box, {27, 0, 10}, {0, 0, 1}, c), 0.0);                 // beside the tall neighbour: its way in is blocked
  EXPECT_GT(suctionSeal(s, box, {20, 0, 10}, {0, 0, 1}, c), 0.99);               // 10 mm from it: free
  EXPECT_DOUBLE_EQ(suctionSeal(s, tall, {45, 0, 40}, {0, 0, 1}, c), 1.0);
  // A tilted normal on the flat face: the rim leaves the tangent plane by r sin(angle).
  const double a = 3 * M_PI / 180;
  c.suction.maxDeviationMm = 1;
  EXPECT_NEAR(suctionSeal(s, box, {-10, 0, 10}, {std::sin(a), 0, std::cos(a)}, c), 1 - 5 * std::tan(a), 0.02);
}

TEST(Pick, GraspsOpenToTheBoxWidthAndANeighbourRejectsThem) {
  Pile alone;
  const int b = alone.add({20, 30, 10}, {0, 0, 5});
  PickConfig c;
  c.gripper.topK = 20;
  const std::vector<PartPick> r = pickScene(alone.ready(), c);
  bool alongX = false, alongY = false;
  for (const Grasp& g : r[b].grasps) {
    EXPECT_GT(g.center.z(), 0);  // between the faces it closes on, inside the box's height
    EXPECT_LT(g.center.z(), 10);
    EXPECT_NEAR(g.R.col(0).z(), 0, 1e-9);  // closing horizontally
    EXPECT_NEAR(g.R.col(2).dot(Vec3d(0, 0, -1)), 1, 1e-9);  // straight down
    EXPECT_NEAR(g.R.determinant(), 1, 1e-9);
    if (std::abs(g.R.col(0).x()) > 0.999) {
      alongX = true;
      EXPECT_NEAR(g.width, 20, 1e-3);
    }
    if (std::abs(g.R.col(0).y()) > 0.999) {
      alongY = true;
      EXPECT_NEAR(g.width, 30, 1e-3);
    }
    EXPECT_GT(g.score, 0);
  }
  EXPECT_TRUE(alongX);
  EXPECT_TRUE(alongY);
  // A block 3 mm from the +x face leaves no room for a 5 mm finger: no grasp closes along x.
  Pile crowded;
  const int b2 = crowded.add({20, 30, 10}, {0, 0, 5});
  crowded.add({10, 60, 20}, {18, 0, 10});
  const std::vector<PartPick> r2 = pickScene(crowded.ready(), c);
  bool x2 = false, y2 = false;
  for (const Grasp& g : r2[b2].grasps) x2 |= std::abs(g.R.col(0).x()) > 0.999, y2 |= std::abs(g.R.col(0).y()) > 0.999;
  EXPECT_FALSE(x2);
  EXPECT_TRUE(y2);
  // Too wide for the gripper: nothing.
  c.gripper.maxWidthMm = 15;
  EXPECT_TRUE(pickScene(alone.ready(), c)[b].grasps.empty());
}

// Interlocked parts (each resting on the other) share a layer below what rests on either.
TEST(Pick, LayersOfACycle) {
  // 0 and 1 rest on each other, 2 rests on 0, 3 on 2; 4 stands alone.
  const std::vector<int> layer = pileLayers({{1, 2}, {0}, {3}, {}, {}});
  EXPECT_EQ(layer, (std::vector<int>{2, 2, 1, 0, 0}));
  EXPECT_EQ(pileLayers({{1}, {0}}), (std::vector<int>{0, 0}));  // nothing outside the pair rests on it
}

TEST(Pick, SameLabelsOnOneAndTwoThreads) {
  Pile p;
  for (int i = 0; i < 12; ++i) p.add({18, 12, 6}, {-60 + 11.0 * i, 3.0 * (i % 3), 3 + 6.0 * (i % 2)}, aboutY(5.0 * (i % 4)));
  const PickScene& s = p.ready();
  std::vector<PartPick> one, two;
  tbb::task_arena(1).execute([&] { one = pickScene(s, PickConfig{}); });
  tbb::task_arena(2).execute([&] { two = pickScene(s, PickConfig{}); });
  ASSERT_EQ(one.size(), two.size());
  for (size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].restsOn, two[i].restsOn);
    EXPECT_EQ(one[i].layer, two[i].layer);
    ASSERT_EQ(one[i].grasps.size(), two[i].grasps.size());
    for (size_t g = 0; g < one[i].grasps.size(); ++g) EXPECT_EQ(one[i].grasps[g].center, two[i].grasps[g].center);
  }
}

}  // namespace
}  // namespace binsynth
