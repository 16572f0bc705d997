#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "assets/model_loader.h"
#include "assets/primitives.h"
#include "core/error.h"
#include "physics/bin_boxes.h"
#include "physics/bin_drop.h"
#include "physics/mesh_penetration.h"
#include "test_physics_helpers.h"

namespace binsynth {

namespace {

const Model& channel() {
  static const Model m = loadModel(std::filesystem::path(BINSYNTH_TEST_DATA) / "../scenes/models/channel.ply", {});
  return m;
}

PartPhysics channelPhysics() { return physicsOf(channel()); }

void expectPlausible(const DropResult& r, const BinSpec& bin, int count) {
  EXPECT_EQ(static_cast<int>(r.worldFromModel.size()), count) << "removed: " << r.removed.size();
  EXPECT_TRUE(r.settled);
  for (const Rigid3d& x : r.worldFromModel) {
    ASSERT_TRUE(x.matrix().allFinite());
    const Vec3d t = x.translation();
    EXPECT_LE(std::abs(t.x()), bin.innerSize.x() / 2);
    EXPECT_LE(std::abs(t.y()), bin.innerSize.y() / 2);
    EXPECT_GE(t.z(), 0.0);
    EXPECT_NEAR(x.linear().determinant(), 1.0, 1e-9);
  }
  EXPECT_LE(r.maxPenetrationParts, 0.5);
  EXPECT_LE(r.maxPenetrationBin, 0.5);
}
}  // namespace

TEST(Physics, NonConvexSamplePartIsDecomposedIntoEnclosingPieces) {
  const PartPhysics p = channelPhysics();
  EXPECT_EQ(p.geometry.method, "patches");
  EXPECT_GE(p.geometry.pieces.size(), 2u);
  // Every render-surface sample lies inside a piece (the pieces hold their triangles).
  EXPECT_TRUE(p.geometry.coverage.ok());
  EXPECT_LT(p.geometry.coverage.worst, 0.05);  // Bullet's hull computer: points within ~0.02 mm of a face may fall out
  EXPECT_EQ(p.geometry.coverage.samples, p.surface->samples.size());
  // The notch stays free: a point in the middle of it is in no piece.
  const Vec3d notch(0, 0, 4.5 - 2.5);
  for (const auto& piece : p.geometry.pieces) EXPECT_GT(convexPolytope(piece.points).planeDistance(notch), 1.0);
  // Mass from the render mesh itself.
  EXPECT_NEAR(p.geometry.mass.volume, p.geometry.meshVolume, 1e-6 * p.geometry.meshVolume);
}

TEST(Physics, CubeComesToRestFlatAtHalfItsSize) {
  const PartPhysics p = physicsOf(boxModel({20, 20, 20}));
  ASSERT_EQ(p.geometry.method, "hull");
  BinSpec bin;
  bin.innerSize = {100, 100, 60};
  DropSpec spec;
  spec.count = 1;
  spec.dropGap = 15;
  const DropResult r = dropParts(p, bin, spec);
  ASSERT_EQ(r.worldFromModel.size(), 1u);
  const Rigid3d& x = r.worldFromModel[0];
  // Rests on the floor: centre at half the size plus at most the collision margin.
  EXPECT_NEAR(x.translation().z(), 10.0 + spec.sim.margin / 2, spec.sim.margin / 2 + 0.05);
  // Flat: one of its axes is vertical.
  const double vertical = (x.linear().transpose() * Vec3d::UnitZ()).cwiseAbs().maxCoeff();
  EXPECT_GT(vertical, std::cos(1.0 * M_PI / 180));
  EXPECT_TRUE(r.settled);
}

TEST(Physics, ThirtyAndThreeHundredPartsSettleInsideWithoutPenetration) {
  const PartPhysics p = channelPhysics();
  BinSpec bin;
  bin.innerSize = {400, 300, 120};
  for (int count : {30, 300}) {
    DropSpec spec;
    spec.count = count;
    spec.seed = 11;
    const DropResult r = dropParts(p, bin, spec);
    expectPlausible(r, bin, count);
    // Re-measured here from the poses alone, on the render meshes.
    const MeshPenetrationReport rep = measureMeshPenetration(std::vector<const PartSurface*>(r.worldFromModel.size(), p.surface.get()),
                                                             r.worldFromModel, bin);
    EXPECT_LE(rep.maxPartPart, 0.5);
    EXPECT_LE(rep.maxPartBin, 0.5);
    if (count == 300) {
      EXPECT_GT(rep.closePairs, 100);  // a pile, not a spread: the check had pairs to judge
    }
  }
}

TEST(Physics, SameSeedSamePosesDifferentSeedDifferentPile) {
  const PartPhysics p = channelPhysics();
  BinSpec bin;
  bin.innerSize = {200, 150, 80};
  DropSpec spec;
  spec.count = 30;
  spec.seed = 5;
  const DropResult a = dropTwiceSame(p, bin, spec);
  spec.seed = 6;
  const DropResult c = dropParts(p, bin, spec);
  double diff = 0;
  for (size_t i = 0; i < std::min(a.worldFromModel.size(), c.worldFromModel.size()); ++i)
    diff += (a.worldFromModel[i].translation() - c.worldFromModel[i].translation()).norm();
  EXPECT_GT(diff, 100.0);
}

TEST(Physics, ImpossibleRequestsAreClearErrors) {
  const PartPhysics p = channelPhysics();
  BinSpec tiny;
  tiny.innerSize = {20, 20, 50};
  DropSpec spec;
  spec.count = 1;
  try {
    dropParts(p, tiny, spec);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("larger than the bin"), std::string::npos) << e.what();
  }
  BinSpec small;
  small.innerSize = {100, 100, 30};
  spec.count = 1000;
  try {
    dropParts(p, small, spec);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("do not fit"), std::string::npos) << e.what();
  }
  // An open surface has no volume: physics refuses it.
  Model plane;
  plane.source = "plane";
  plane.parts.push_back({makePlane(10, 10), -1});
  EXPECT_THROW(physicsOf(plane), InputError);
}

TEST(Physics, TimeLimitEndsEvenAnUnsettledDrop) {
  const PartPhysics p = channelPhysics();
  BinSpec bin;
  bin.innerSize = {200, 150, 80};
  DropSpec spec;
  spec.count = 20;
  spec.sim.maxTime = 0.05;  // far too short to settle
  const DropResult r = dropParts(p, bin, spec);
  EXPECT_FALSE(r.settled);
  EXPECT_LE(r.simulatedSeconds, 0.05 + spec.sim.timeStep);
  // Parts still falling are reported, never silently kept.
  EXPECT_EQ(r.worldFromModel.size() + r.removed.size(), 20u);
  EXPECT_FALSE(r.removed.empty());
  for (const auto& rm : r.removed) EXPECT_FALSE(rm.reason.empty());
}

TEST(Physics, DecompositionCacheIsUsedSecondTime) {
  const auto dir = std::filesystem::temp_directory_path() / ("binsynth_cache_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const auto surface = makePartSurface(channel());
  const CollisionGeometry a = buildCollisionGeometry(channel(), *surface, CollisionMethod::Decompose, {}, dir);
  const CollisionGeometry b = buildCollisionGeometry(channel(), *surface, CollisionMethod::Decompose, {}, dir);
  EXPECT_FALSE(a.fromCache);
  EXPECT_TRUE(b.fromCache);
  ASSERT_EQ(a.pieces.size(), b.pieces.size());
  for (size_t i = 0; i < a.pieces.size(); ++i) EXPECT_EQ(a.pieces[i].points, b.pieces[i].points);
  std::filesystem::remove_all(dir);
}

}  // namespace binsynth

namespace binsynth {

TEST(Physics, UserBinMeshHoldsThePileLikeTheBoxBin) {
  const PartPhysics p = channelPhysics();
  BinSpec bin;
  bin.innerSize = {200, 150, 80};
  Model mesh;
  mesh.source = "user bin";
  // The box bin's own geometry as a triangle mesh: the pile must behave the same way.
  TriangleMesh m = makeBin(bin.innerSize, 6.0);
  mesh.parts.push_back({m, -1});
  bin.mesh = std::make_shared<const Model>(mesh);
  DropSpec spec;
  spec.count = 30;
  spec.seed = 4;
  const DropResult r = dropParts(p, bin, spec);
  // Triangle-mesh contacts are less robust than box contacts: a part may slip through a seam of
  // the floor. It must then be reported, never written.
  EXPECT_GE(r.worldFromModel.size(), 27u);
  EXPECT_EQ(r.worldFromModel.size() + r.removed.size(), 30u);
  expectPlausible(r, bin, static_cast<int>(r.worldFromModel.size()));
  EXPECT_GT(measureMeshPenetration(std::vector<const PartSurface*>(r.worldFromModel.size(), p.surface.get()), r.worldFromModel, bin).closePairs,
            10);
}

}  // namespace binsynth

namespace binsynth {

// Funnel walls: the boxes' inner faces run from the floor's edge, inset by z tan(slope), up to the
// rim's opening (points 0.1 mm in front of a face lie in no box, 0.1 mm behind it in one), and a
// pile dropped into them settles whole, inside the floor, without overlaps.
TEST(Physics, FunnelWallsLeanOutwardsAndHoldThePile) {
  BinSpec bin;
  bin.innerSize = {200, 150, 80};
  bin.wall = 6;
  bin.wallSlopeDeg = 12;
  const double t = std::tan(12 * M_PI / 180), c = std::cos(12 * M_PI / 180), s = std::sin(12 * M_PI / 180);
  const std::vector<BoxPiece> boxes = binBoxes(bin);
  auto depth = [&](const Vec3d& p) {
    double d = -1e9;
    for (const BoxPiece& b : boxes) d = std::max(d, (b.halfExtents - (b.rotation.transpose() * (p - b.center)).cwiseAbs()).minCoeff());
    return d;
  };
  for (const double z : {2.0, 40.0, 78.0}) {
    const double x = 100 - (80 - z) * t;  // the +x wall's inner face at height z
    const Vec3d inward(-c, 0, s);
    EXPECT_LT(depth(Vec3d(x, 10, z) + 0.1 * inward), 0) << z;
    EXPECT_GT(depth(Vec3d(x, 10, z) - 0.1 * inward), 0) << z;
    const double y = 75 - (80 - z) * t;  // the -y wall's
    EXPECT_LT(depth(Vec3d(-20, -y, z) + 0.1 * Vec3d(0, c, s)), 0) << z;
    EXPECT_GT(depth(Vec3d(-20, -y, z) - 0.1 * Vec3d(0, c, s)), 0) << z;
  }
  EXPECT_GT(depth(Vec3d(0, 0, -1)), 0);  // the floor
  const PartPhysics p = channelPhysics();
  DropSpec spec;
  spec.count = 40;
  spec.seed = 9;
  const DropResult r = dropTwiceSame(p, bin, spec);
  EXPECT_EQ(r.worldFromModel.size(), 40u) << removalSummary(r.removed);
  EXPECT_LT(r.maxPenetrationBin, 0.5);
  EXPECT_LT(r.maxPenetrationParts, 0.5);
  for (const Rigid3d& x : r.worldFromModel) {
    const Vec3d o = x.translation();
    EXPECT_LT(std::abs(o.x()), 100 - (80 - o.z()) * t + 1) << o.transpose();
    EXPECT_LT(std::abs(o.y()), 75 - (80 - o.z()) * t + 1) << o.transpose();
  }
}

// A user bin mesh whose funnel walls reach into the spawn grid: slots touching the mesh are
// passed over, so no part starts inside a wall.
TEST(Physics, UserFunnelMeshSpawnsClearOfItsWalls) {
  BinSpec boxes;
  boxes.innerSize = {200, 150, 80};
  boxes.wall = 6;
  boxes.wallSlopeDeg = 15;
  Model mesh;
  mesh.source = "user funnel";
  mesh.parts.push_back({binBoxesMesh(boxes), -1});
  BinSpec bin;
  bin.innerSize = boxes.innerSize;
  bin.mesh = std::make_shared<const Model>(mesh);
  const PartPhysics p = channelPhysics();
  DropSpec spec;
  spec.count = 40;
  spec.seed = 5;
  const DropResult r = dropParts(p, bin, spec);
  EXPECT_GE(r.worldFromModel.size(), 37u) << removalSummary(r.removed);
  EXPECT_EQ(r.worldFromModel.size() + r.removed.size(), 40u);
}

TEST(Physics, MixedKindsShareOnePileWithoutPenetration) {
  // Parts plus distractor-like bodies of other shapes and sizes in one drop.
  const PartPhysics part = channelPhysics();
  Model cyl;
  cyl.source = "cylinder";
  cyl.parts.push_back({makeCylinder(12, 30), -1});
  const PartPhysics bigBox = physicsOf(boxModel({45, 30, 12}), CollisionMethod::Hull), cylinder = physicsOf(cyl, CollisionMethod::Hull);
  BinSpec bin;
  bin.innerSize = {200, 150, 80};
  DropSpec spec;
  spec.seed = 4;
  const std::vector<DropKind> kinds{{part, 25}, {bigBox, 2}, {cylinder, 3}};
  const DropResult r = dropMixed(kinds, bin, spec);
  ASSERT_EQ(r.kind.size(), r.worldFromModel.size());
  std::vector<int> perKind(3, 0);
  std::vector<const PartSurface*> surfaceOf;
  for (int k : r.kind) {
    ASSERT_GE(k, 0);
    ASSERT_LT(k, 3);
    ++perKind[k];
    surfaceOf.push_back(kinds[k].physics.surface.get());
  }
  EXPECT_EQ(perKind[0] + perKind[1] + perKind[2] + static_cast<int>(r.removed.size()), 30);
  EXPECT_GE(perKind[0], 24);
  EXPECT_EQ(perKind[1], 2);
  EXPECT_EQ(perKind[2], 3);
  EXPECT_TRUE(r.settled);
  // Re-measured with each body's own render mesh.
  const MeshPenetrationReport rep = measureMeshPenetration(surfaceOf, r.worldFromModel, bin);
  EXPECT_LE(rep.maxPartPart, 0.5);
  EXPECT_LE(rep.maxPartBin, 0.5);
  EXPECT_DOUBLE_EQ(rep.maxPartPart, r.maxPenetrationParts);
  // Same seed, same pile.
  const DropResult again = dropMixed(kinds, bin, spec);
  EXPECT_EQ(again.kind, r.kind);
  for (size_t i = 0; i < r.worldFromModel.size(); ++i) EXPECT_TRUE(again.worldFromModel[i].isApprox(r.worldFromModel[i], 0));
}

TEST(Physics, CylinderPrimitiveIsClosedAndOutwardFacing) {
  const int n = 64;
  const TriangleMesh m = makeCylinder(10, 20, n);
  // The inscribed polygon's area times the height; positive = triangles face outwards.
  const double expected = 0.5 * n * 100 * std::sin(2 * M_PI / n) * 20;
  EXPECT_NEAR(meshVolume(m), expected, 1e-3 * expected);
  EXPECT_NEAR(meshVolume(weldVertices(m)), expected, 1e-3 * expected);
}

TEST(Physics, OneKindMixedDropIsTheSingleKindDrop) {
  const PartPhysics p = channelPhysics();
  BinSpec bin;
  DropSpec spec;
  spec.count = 20;
  spec.seed = 9;
  const DropResult a = dropParts(p, bin, spec), b = dropMixed({{p, 20}}, bin, spec);
  ASSERT_EQ(a.worldFromModel.size(), b.worldFromModel.size());
  for (size_t i = 0; i < a.worldFromModel.size(); ++i) EXPECT_TRUE(a.worldFromModel[i].isApprox(b.worldFromModel[i], 0));
}

}  // namespace binsynth
