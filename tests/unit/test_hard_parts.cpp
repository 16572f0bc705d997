// Physics on parts shaped like real industrial CAD (scripts/make_parts.py): the collision
// pieces enclose the render mesh, and settled piles do not interpenetrate, measured on the
// posed render meshes.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "assets/model_loader.h"
#include "assets/primitives.h"
#include "core/error.h"
#include "physics/mesh_penetration.h"
#include "test_physics_helpers.h"

namespace binsynth {

namespace {

Rigid3d translation(const Vec3d& t) {
  Rigid3d x = Rigid3d::Identity();
  x.translation() = t;
  return x;
}

const char* kHardParts[] = {"pegs", "l_bracket", "t_bracket", "cup", "fin", "ring", "blind_hole", "boss"};

}  // namespace

TEST(MeshPenetration, TwoBoxesPosedOneMillimetreIntoEachOtherReportOneMillimetre) {
  const auto box = makePartSurface(boxModel({20, 20, 20}));
  for (const double overlap : {1.0, 0.3, 2.5}) {
    const MeshPenetrationReport r = measureMeshPenetration({box.get(), box.get()}, {translation({0, 0, 50}), translation({20 - overlap, 3, 52})},
                                                           BinSpec{}, 0.5);
    EXPECT_NEAR(r.maxPartPart, overlap, 0.02) << overlap;
    EXPECT_EQ(r.closePairs, 1);
    EXPECT_EQ(r.overlaps.size(), overlap > 0.5 ? 1u : 0u);
  }
  // Touching and apart: 0.
  EXPECT_EQ(measureMeshPenetration({box.get(), box.get()}, {translation({0, 0, 50}), translation({20.01, 0, 50})}, BinSpec{}).maxPartPart, 0.0);
  // Rotated: a corner 1 mm deep into a face.
  Rigid3d tilted = Rigid3d::Identity();
  tilted.linear() = Eigen::AngleAxisd(M_PI / 4, Vec3d::UnitZ()).toRotationMatrix();
  tilted.translation() = Vec3d(10 + 10 * std::sqrt(2.0) - 1.0, 0, 50);
  EXPECT_NEAR(measureMeshPenetration({box.get(), box.get()}, {translation({0, 0, 50}), tilted}, BinSpec{}).maxPartPart, 1.0, 0.02);
}

TEST(MeshPenetration, PartsInTheFloorAndWallsAreMeasured) {
  const auto box = makePartSurface(boxModel({20, 20, 20}));
  BinSpec bin;
  bin.innerSize = {100, 100, 60};
  // 1.5 mm below the floor top, and 0.7 mm into the +x wall.
  const MeshPenetrationReport r =
      measureMeshPenetration({box.get(), box.get()}, {translation({0, 0, 10 - 1.5}), translation({50 - 10 + 0.7, 20, 30})}, bin);
  EXPECT_NEAR(r.partBin[0], 1.5, 0.02);
  EXPECT_NEAR(r.partBin[1], 0.7, 0.02);
  EXPECT_NEAR(r.maxPartBin, 1.5, 0.02);
}

TEST(MeshPenetration, NestedPartsInACupCavityDoNotCount) {
  // A small box inside the cup's cavity is clear of the cup's material.
  const auto cup = makePartSurface(loadModel(hardPartPath("cup"), {}));
  const auto box = makePartSurface(boxModel({6, 6, 6}));
  const MeshPenetrationReport r = measureMeshPenetration({cup.get(), box.get()}, {translation({0, 0, 50}), translation({0, 0, 50})}, BinSpec{});
  EXPECT_EQ(r.maxPartPart, 0.0);
  // A thin plate pushed 1 mm into the cup's inner wall, where a vertex of the 48-gon stands at
  // the inner radius 10.5 mm.
  const auto plate = makePartSurface(boxModel({6, 0.5, 6}));
  const MeshPenetrationReport w =
      measureMeshPenetration({cup.get(), plate.get()}, {translation({0, 0, 50}), translation({10.5 - 3 + 1.0, 0, 50})}, BinSpec{});
  EXPECT_NEAR(w.maxPartPart, 1.0, 0.05);  // as deep as it pokes, not half the 1.5 mm wall
  // Pierced right through the wall (3 mm in, out the other side): at least the wall's 1.5 mm.
  const MeshPenetrationReport through =
      measureMeshPenetration({cup.get(), plate.get()}, {translation({0, 0, 50}), translation({10.5 - 3 + 3.0, 0, 50})}, BinSpec{});
  EXPECT_GE(through.maxPartPart, 1.45);
}

TEST(HardParts, AreStronglyNonConvexAndEnclosedByTheirPieces) {
  int stronglyNonConvex = 0;
  for (const char* name : kHardParts) {
    const Model m = loadModel(hardPartPath(name), {});
    const PartPhysics p = physicsOf(m);
    const CollisionGeometry& g = p.geometry;
    const double ratio = g.meshVolume / g.hullVolume;
    stronglyNonConvex += ratio < 0.7;
    EXPECT_EQ(g.method, "patches") << name;
    EXPECT_TRUE(g.coverage.ok()) << name << ": " << g.coverage.outside << " samples outside";
    // Bullet's hull computer drops points within ~0.02 mm of a hull face: far inside the tolerance.
    EXPECT_LT(g.coverage.worst, 0.05) << name;
    EXPECT_LT(g.seconds, 20.0) << name;
    // Pieces stay within the excess tolerance of the mesh: test by their vertices.
    double worstOut = 0;
    for (const auto& piece : g.pieces)
      for (const Vec3d& v : piece.points)
        if (!p.surface->query.inside(v)) worstOut = std::max(worstOut, p.surface->query.distance(v));
    EXPECT_LE(worstOut, 0.3 + 1e-3) << name;
    RecordProperty(name, fmt::format("ratio {:.2f}, {} pieces", ratio, g.pieces.size()));
  }
  EXPECT_GE(stronglyNonConvex, 3);
}

// One test per part, so that CTest runs them in parallel.
class HardPartDrop : public ::testing::TestWithParam<const char*> {};

TEST_P(HardPartDrop, ThirtyAndThreeHundredSettleWithoutRenderMeshPenetration) {
  const char* name = GetParam();
  const PartPhysics p = physicsOf(loadModel(hardPartPath(name), {}));
  for (const int count : {30, 300}) {
    BinSpec bin;
    bin.innerSize = {400, 300, 150};
    DropSpec spec;
    spec.count = count;
    spec.seed = 3;
    const DropResult r = dropParts(p, bin, spec);
    // Re-measured from the poses alone.
    const MeshPenetrationReport rep =
        measureMeshPenetration(std::vector<const PartSurface*>(r.worldFromModel.size(), p.surface.get()), r.worldFromModel, bin);
    EXPECT_LE(rep.maxPartPart, 0.5) << name << " x" << count;
    EXPECT_LE(rep.maxPartBin, 0.5) << name << " x" << count;
    EXPECT_DOUBLE_EQ(rep.maxPartPart, r.maxPenetrationParts);
    // Nearly all of them are placed; what is not is listed with its reason.
    EXPECT_EQ(r.worldFromModel.size() + r.removed.size(), size_t(count));
    EXPECT_GE(r.worldFromModel.size(), size_t(count * 0.95)) << name << " x" << count << ": " << removalSummary(r.removed);
    RecordProperty(fmt::format("x{}", count), fmt::format("{:.1f} s wall, max {:.3f} mm, removed {}", r.wallSeconds, rep.maxPartPart, r.removed.size()));
  }
}

INSTANTIATE_TEST_SUITE_P(Parts, HardPartDrop, ::testing::ValuesIn(kHardParts),
                         [](const ::testing::TestParamInfo<const char*>& info) { return std::string(info.param); });

TEST(HardParts, OverfullBinWarnsAndStrictFails) {
  const PartPhysics p = physicsOf(loadModel(hardPartPath("cup"), {}));
  BinSpec bin;
  bin.innerSize = {90, 90, 12};  // cups 20-24 mm tall however they lie: above a 12 mm rim
  DropSpec spec;
  spec.count = 3;
  const DropResult r = dropParts(p, bin, spec);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.front().find("above the bin rim"), std::string::npos) << r.warnings.front();
  EXPECT_GT(r.pileTop, 12.0);
  spec.strict = true;
  EXPECT_THROW(dropParts(p, bin, spec), InputError);
}

}  // namespace binsynth

namespace binsynth {

TEST(HardParts, UserCollisionMeshMustEncloseTheRenderMesh) {
  const Model render = loadModel(hardPartPath("l_bracket"), {});
  const auto surface = makePartSurface(render);
  // One box per leg, as a user would model them: 30 x 16 x 3 and 3 x 16 x 25 mm (the profile is
  // centred on its bounding box, 30 x 25 mm in x-z).
  auto legs = [&](double grow) {
    Model m;
    m.source = "legs";
    // (the upright box stops 0.5 mm above the floor: boxes sharing a corner would be welded into one component)
    TriangleMesh a = makeBox(Vec3d(30 + grow, 16 + grow, 3 + grow)), b = makeBox(Vec3d(3 + grow, 16 + grow, 24.5 + grow));
    for (auto& p : a.positions) p += Vec3f(0, 0, -11);
    for (auto& p : b.positions) p += Vec3f(-13.5f, 0, 0.25f);
    m.parts.push_back({a, -1});
    m.parts.push_back({b, -1});
    return m;
  };
  const CollisionGeometry ok = collisionFromComponents(legs(0.0), render, *surface, 0.2);
  EXPECT_EQ(ok.pieces.size(), 2u);
  EXPECT_TRUE(ok.coverage.ok());
  // 1 mm too small all round: half a millimetre of the surface sticks out everywhere.
  try {
    collisionFromComponents(legs(-1.0), render, *surface, 0.2);
    FAIL() << "a collision mesh inside the render mesh was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("render surface more than 0.2 mm outside"), std::string::npos) << e.what();
  }
}

}  // namespace binsynth

namespace binsynth {

TEST(HardParts, SameSeedSamePoses) {
  const PartPhysics p = physicsOf(loadModel(hardPartPath("t_bracket"), {}));
  BinSpec bin;
  bin.innerSize = {200, 150, 80};
  DropSpec spec;
  spec.count = 30;
  spec.seed = 8;
  EXPECT_GE(dropTwiceSame(p, bin, spec).worldFromModel.size(), 28u);
}

}  // namespace binsynth
