// Dataset-layer rules: bop19 visible masks against an independent re-implementation of the
// BOP toolkit's rule, procedural floor textures, bin appearance draws.
#include <gtest/gtest.h>

#include <cmath>

#include "assets/procedural_texture.h"
#include "core/rng.h"
#include "dataset/bop_model_writer.h"
#include "dataset/encode.h"
#include "dataset/gt_info.h"
#include "dataset/visibility.h"
#include "jobs/scene_randomizer.h"
#include "render/ground_truth.h"
#include "test_scenes.h"

namespace binsynth {
using namespace test;

namespace {

// Camera at the origin looking along +z: a large box B (front face at z = 290), a 2 mm plate A
// lying on B's front face, and a small box C 80 mm in front of B.
Scene contactScene() {
  Scene s = emptySceneAtOrigin(smallIntrinsics(160, 120, 150));
  const int big = addModel(s, makeBox(Vec3d(90, 60, 20)));
  const int plate = addModel(s, makeBox(Vec3d(24, 20, 2)));
  const int small = addModel(s, makeBox(Vec3d(14, 14, 10)));
  s.addInstance("B", big, pose({-5, 0, 300}, 4, {1, 1, 0}), 0, 1);
  s.addInstance("A", plate, pose({-12, 4, 289}), 0, 2);   // back face at z = 290: touches B
  s.addInstance("C", small, pose({20, -8, 205}), 0, 3);   // 80 mm in front of B
  return s;
}

GroundTruth renderWith(const Scene& s, bool amodalDepth) {
  EmbreeDevice dev;
  EmbreeScene es(dev, s);
  GroundTruthOptions o;
  o.amodalDepth = amodalDepth;
  return renderGroundTruth(es, o);
}

// bop_toolkit's rule written out from its definition, with the instance's depth from a
// separate render of that instance alone (the toolkit renders d_gt separately too).
std::vector<uint8_t> toolkitVisibleMask(const Scene& s, int instance, const GroundTruth& sceneGt, double depthScale, double delta) {
  Scene alone = s;
  alone.instances = {s.instances[instance]};
  EmbreeDevice dev;
  EmbreeScene es(dev, alone);
  GroundTruth a;
  tracePrimary(es, a);
  const PinholeIntrinsics& k = s.camera.intrinsics;
  std::vector<uint8_t> mask(a.depth.size(), 0);
  for (int y = 0; y < k.height; ++y)
    for (int x = 0; x < k.width; ++x) {
      const size_t p = a.index(x, y);
      const double f = std::sqrt(1 + std::pow((x - k.cx) / k.fx, 2) + std::pow((y - k.cy) / k.fy, 2));
      const double distGt = a.depth[p] * f;
      const double distIm = std::round(sceneGt.depth[p] / depthScale) * depthScale * f;
      mask[p] = distGt > 0 && (distGt - distIm <= delta || distIm == 0);
    }
  return mask;
}

std::vector<uint8_t> fullImage(const VisibleMask& m, int w, int h) {
  std::vector<uint8_t> img(static_cast<size_t>(w) * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img[static_cast<size_t>(y) * w + x] = m.at(x, y);
  return img;
}

}  // namespace

TEST(Visibility, Bop19MatchesTheToolkitRuleAndExactStaysAPartition) {
  const Scene s = contactScene();
  const GroundTruth gt = renderWith(s, true);
  const PinholeIntrinsics& k = s.camera.intrinsics;
  const double scale = 0.1, delta = 5;
  const auto bop19 = bop19VisibleMasks(gt, k, scale, delta);
  const auto exact = exactVisibleMasks(gt);
  ASSERT_EQ(bop19.size(), 3u);
  int64_t overlapAB = 0, bBehindC = 0;
  for (int i = 0; i < 3; ++i) {
    const std::vector<uint8_t> expected = toolkitVisibleMask(s, i, gt, scale, delta);
    const std::vector<uint8_t> actual = fullImage(bop19[i], k.width, k.height);
    int64_t differ = 0, count = 0;
    for (size_t p = 0; p < expected.size(); ++p) {
      differ += expected[p] != actual[p];
      count += actual[p];
    }
    // Two renders of the same surface (alone vs. through the amodal pass) may disagree on a
    // silhouette pixel centre by float rounding; nothing more.
    EXPECT_LE(differ, 3) << "instance " << i;
    EXPECT_EQ(count, bop19[i].count);
    // Exact visible pixels are bop19-visible too (the first hit is within delta of itself).
    for (int y = 0; y < k.height; ++y)
      for (int x = 0; x < k.width; ++x)
        if (exact[i].at(x, y)) {
          EXPECT_TRUE(bop19[i].at(x, y)) << i << " at " << x << "," << y;
        }
  }
  for (int y = 0; y < k.height; ++y)
    for (int x = 0; x < k.width; ++x) {
      overlapAB += bop19[0].at(x, y) && bop19[1].at(x, y);
      bBehindC += bop19[0].at(x, y) && gt.instance[gt.index(x, y)] == 2;
      EXPECT_LE(int(exact[0].at(x, y)) + int(exact[1].at(x, y)) + int(exact[2].at(x, y)), 1) << "exact masks overlap";
    }
  // B under the 2 mm plate is visible by the toolkit's rule (dist difference 2-4 mm < 5 mm)...
  EXPECT_GT(exact[1].count, 100);
  EXPECT_GT(overlapAB, exact[1].count * 8 / 10);
  // ... but not behind C, 80 mm in front of it.
  EXPECT_EQ(bBehindC, 0);
  // Statistics follow the masks of the rule.
  const auto infos = computeAllGtInfo(gt, bop19);
  EXPECT_EQ(infos[0].pxCountVisib, bop19[0].count);
  EXPECT_GT(infos[0].pxCountVisib, computeAllGtInfo(gt)[0].pxCountVisib);
}

TEST(Visibility, Bop19NeedsTheAmodalDepth) {
  const Scene s = contactScene();
  const GroundTruth gt = renderWith(s, false);
  EXPECT_THROW(bop19VisibleMasks(gt, s.camera.intrinsics, 0.1, 5), std::logic_error);
}

TEST(Visibility, AmodalDepthDoesNotChangeTheAmodalMasks) {
  const Scene s = contactScene();
  const GroundTruth a = renderWith(s, false), b = renderWith(s, true);
  for (size_t i = 0; i < a.amodal.size(); ++i) {
    EXPECT_EQ(a.amodal[i].covered, b.amodal[i].covered) << i;
    EXPECT_EQ(a.amodal[i].pxCountAll, b.amodal[i].pxCountAll) << i;
  }
}

TEST(ProceduralTexture, DeterministicTileableAndVaried) {
  for (int p = 0; p < kProceduralPatternCount; ++p) {
    const auto pattern = static_cast<ProceduralPattern>(p);
    Rng r1(7), r2(7), r3(8);
    const ImageF a = proceduralTexture(pattern, r1, 64), b = proceduralTexture(pattern, r2, 64), c = proceduralTexture(pattern, r3, 64);
    EXPECT_EQ(a.pixels, b.pixels) << proceduralPatternName(pattern);
    EXPECT_NE(a.pixels, c.pixels) << proceduralPatternName(pattern);
    double minV = 1, maxV = 0, seam = 0, inner = 0;
    for (int y = 0; y < 64; ++y)
      for (int ch = 0; ch < 3; ++ch) {
        minV = std::min(minV, double(a.at(0, y, ch)));
        maxV = std::max(maxV, double(a.at(0, y, ch)));
        seam += std::abs(a.at(0, y, ch) - a.at(63, y, ch)) + std::abs(a.at(y, 0, ch) - a.at(y, 63, ch));
        inner += std::abs(a.at(31, y, ch) - a.at(32, y, ch)) + std::abs(a.at(y, 31, ch) - a.at(y, 32, ch));
      }
    EXPECT_GE(minV, 0.0);
    EXPECT_LE(maxV, 1.0);
    // Wrapping across the edge is no rougher than crossing the middle (plus slack for a
    // pattern edge that happens to fall there).
    EXPECT_LE(seam, 2 * inner + 64 * 3 * 0.05) << proceduralPatternName(pattern);
  }
}

TEST(SceneRandomizer, BinMaterialDrawsStayWithinTheirJitter) {
  Material blue;
  blue.baseColor = Vec3f(0.03f, 0.12f, 0.42f);
  Material grey;
  grey.baseColor = Vec3f(0.3f, 0.3f, 0.3f);
  Rng rng(3);
  int blues = 0;
  for (int i = 0; i < 200; ++i) {
    const Material m = drawBinMaterial(rng, {blue, grey}, 20, 0.2);
    const Vec3f c = m.baseColor;
    ASSERT_TRUE(c.allFinite());
    const bool isGrey = std::abs(c.x() - c.y()) < 1e-5 && std::abs(c.y() - c.z()) < 1e-5;
    if (isGrey) {
      EXPECT_NEAR(c.x(), 0.3, 0.3 * 0.2 + 1e-5);
    } else {
      ++blues;
      EXPECT_GT(c.z(), c.x());  // hue within +-20 degrees of blue stays blue-dominated
      EXPECT_NEAR(c.maxCoeff(), 0.42, 0.42 * 0.2 + 1e-5);
    }
  }
  EXPECT_GT(blues, 60);
  EXPECT_LT(blues, 140);
  Rng again(3), other(3);
  EXPECT_EQ(drawBinMaterial(again, {blue}, 0, 0).baseColor, blue.baseColor);  // no jitter: the preset itself
  (void)other;
}

TEST(SceneRandomizer, FloorTexturesRepeatPerTile) {
  DatasetConfig c;
  c.floor.textures = FloorConfig::Textures::Procedural;
  c.floor.tileMm = {250, 250};
  Material base;
  Rng rng(5);
  const Material m = drawFloorMaterial(rng, base, c, Vec2d(5000, 2500));
  ASSERT_TRUE(m.baseColorImage);
  EXPECT_FLOAT_EQ(m.uvScale.x(), 20.0f);
  EXPECT_FLOAT_EQ(m.uvScale.y(), 10.0f);
  c.floor.textures = FloorConfig::Textures::None;
  const Material plain = drawFloorMaterial(rng, base, c, Vec2d(5000, 2500));
  EXPECT_FALSE(plain.baseColorImage);
  EXPECT_TRUE(plain.baseColorTexture.empty());
}

}  // namespace binsynth

namespace binsynth {

static double bruteDiameter(const std::vector<Vec3d>& p) {
  double d2 = 0;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j) d2 = std::max(d2, (p[i] - p[j]).squaredNorm());
  return std::sqrt(d2);
}

// Exact up to kExactDiameterPoints; above, never longer than the truth and at most 0.098 % short,
// on the hardest input (points on a sphere, where every antipodal pair is nearly a diameter) and
// on an elongated, tilted cloud.
TEST(ModelInfo, DiameterIsExactForSmallSetsAndWithinItsBoundForLargeOnes) {
  Rng rng(7);
  auto sphere = [&](size_t n, double r) {
    std::vector<Vec3d> p;
    while (p.size() < n) {
      const Vec3d v(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      if (v.norm() > 0.1 && v.norm() <= 1) p.push_back(v.normalized() * r);
    }
    return p;
  };
  const std::vector<Vec3d> small = sphere(3000, 25);
  EXPECT_DOUBLE_EQ(vertexDiameter(small), bruteDiameter(small));
  for (int shape = 0; shape < 2; ++shape) {
    std::vector<Vec3d> p = sphere(20000, 25);
    if (shape == 1) {
      const Mat3d R = Eigen::AngleAxisd(0.7, Vec3d(1, 2, 3).normalized()).toRotationMatrix();
      for (Vec3d& v : p) v = R * Vec3d(v.x() * 3, v.y() * 0.5, v.z() * 0.2) + Vec3d(100, -40, 7);
    }
    const double exact = bruteDiameter(p), got = vertexDiameter(p);
    EXPECT_LE(got, exact + 1e-9) << shape;
    EXPECT_GE(got, exact * (1 - 0.00098)) << shape;
  }
}

}  // namespace binsynth

#include "assets/model_loader.h"
#include "dataset/bop_symmetry.h"

namespace binsynth {

static Mat4d rot180(int axis) {
  Mat4d m = Mat4d::Identity();
  for (int a = 0; a < 3; ++a)
    if (a != axis) m(a, a) = -1;
  return m;
}

// The symmetry round trip: declared transforms map the shipped parts onto themselves (every
// sampled vertex within 1e-6 of the diameter from the surface); a wrong one is far off; the
// models_info form survives writing and reading back.
TEST(Symmetry, DeclaredTransformsMapThePartsOntoThemselves) {
  const std::string models = std::string(BINSYNTH_TEST_DATA) + "/../scenes/models/";
  const Model plate = loadModel(models + "plate.ply", {}), channel = loadModel(models + "channel.ply", {});
  SymmetrySpec plateSym, channelSym, wrong;
  plateSym.discrete = {rot180(0)};    // the plate: 180 degrees about x (the hole lies on the x axis)
  channelSym.discrete = {rot180(2)};  // the U-channel: 180 degrees about z
  wrong.discrete = {rot180(2)};       // not the plate's: the off-centre hole moves
  const double dPlate = plate.bounds().size().norm(), dChannel = channel.bounds().size().norm();
  for (double m : symmetryMisfit(plate, plateSym)) EXPECT_LE(m, 1e-6 * dPlate);
  for (double m : symmetryMisfit(channel, channelSym)) EXPECT_LE(m, 1e-6 * dChannel);
  EXPECT_GT(symmetryMisfit(plate, wrong)[0], 1.0);
  const Aabb3d box = plate.bounds();
  EXPECT_TRUE(symmetryProblems(plateSym, box.lo, box.hi).empty());
  SymmetrySpec shifted = plateSym;
  shifted.discrete[0](0, 3) = 500;  // a translation in the wrong units
  EXPECT_EQ(symmetryProblems(shifted, box.lo, box.hi).size(), 1u);
  SymmetrySpec mirror;
  mirror.discrete = {Mat4d::Identity()};
  mirror.discrete[0](0, 0) = -1;  // a reflection is no rigid motion
  EXPECT_EQ(symmetryProblems(mirror, box.lo, box.hi).size(), 1u);
  SymmetrySpec both = plateSym;
  both.continuous.push_back({Vec3d(0, 0, 1), Vec3d(1, 2, 0)});
  nlohmann::json entry;
  addSymmetryFields(both, entry);
  const SymmetrySpec back = symmetriesFromJson(entry, "test");
  ASSERT_EQ(back.discrete.size(), 1u);
  ASSERT_EQ(back.continuous.size(), 1u);
  EXPECT_EQ(back.discrete[0], both.discrete[0]);
  EXPECT_EQ(back.continuous[0].offset, Vec3d(1, 2, 0));
}

}  // namespace binsynth
