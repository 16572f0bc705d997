#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include "assets/model_loader.h"
#include "assets/primitives.h"
#include <cstring>
#include "codebook/codebook_builder.h"
#include "codebook/npy_writer.h"
#include "core/rng.h"
#include "temp_dir.h"

namespace binsynth {
using test::TempDir;

namespace {

// The reference construction, transcribed independently from AAE's view_sampler.py
// (hinter_sampling + sample_views) and dataset.py (viewsphere_for_embedding).
std::vector<Mat3d> referenceAae(int minViews, int numCyclo, bool linspaceEndpoint, size_t maxEntries) {
  const double c = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3d> pts = {{-1, c, 0}, {1, c, 0}, {-1, -c, 0}, {1, -c, 0}, {0, -1, c}, {0, 1, c},
                            {0, -1, -c}, {0, 1, -c}, {c, 0, -1}, {c, 0, 1}, {-c, 0, -1}, {-c, 0, 1}};
  std::vector<std::array<int, 3>> faces = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                           {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                           {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  while (static_cast<int>(pts.size()) < minViews) {
    std::map<std::pair<int, int>, int> edgePt;
    std::vector<std::array<int, 3>> nf;
    for (const auto& f : faces) {
      std::vector<int> ids(f.begin(), f.end());
      for (int i = 0; i < 3; ++i) {
        std::pair<int, int> e(std::min(f[i], f[(i + 1) % 3]), std::max(f[i], f[(i + 1) % 3]));
        auto it = edgePt.find(e);
        if (it == edgePt.end()) {
          edgePt[e] = static_cast<int>(pts.size());
          ids.push_back(static_cast<int>(pts.size()));
          pts.push_back(0.5 * (pts[e.first] + pts[e.second]));
        } else {
          ids.push_back(it->second);
        }
      }
      nf.push_back({ids[0], ids[3], ids[5]});
      nf.push_back({ids[3], ids[1], ids[4]});
      nf.push_back({ids[3], ids[4], ids[5]});
      nf.push_back({ids[5], ids[4], ids[2]});
    }
    faces = nf;
  }
  for (auto& p : pts) p.normalize();
  std::vector<std::set<int>> conns(pts.size());
  for (const auto& f : faces)
    for (int i = 0; i < 3; ++i) {
      conns[f[i]].insert(f[(i + 1) % 3]);
      conns[f[i]].insert(f[(i + 2) % 3]);
    }
  auto az = [](const Vec3d& p) { return std::fmod(std::atan2(p.y(), p.x()) + 2 * M_PI, 2 * M_PI); };
  int top = 0;
  for (size_t i = 0; i < pts.size(); ++i)
    if (pts[i].z() > pts[top].z()) top = static_cast<int>(i);
  std::vector<int> order, todo = {top};
  std::vector<bool> done(pts.size(), false);
  while (order.size() != pts.size()) {
    std::stable_sort(todo.begin(), todo.end(), [&](int a, int b) { return az(pts[a]) < az(pts[b]); });
    std::set<int> next;
    for (int id : todo) {
      order.push_back(id);
      done[id] = true;
      next.insert(conns[id].begin(), conns[id].end());
    }
    todo.clear();
    for (int id : next)
      if (!done[id]) todo.push_back(id);
  }
  std::vector<Mat3d> out;
  for (int id : order) {
    const Vec3d pt = pts[id];
    Vec3d f = -pt;
    f.normalize();
    Vec3d s = f.cross(Vec3d(0, 0, 1));
    if (s.isZero(0)) s = Vec3d(1, 0, 0);
    s.normalize();
    const Vec3d u = s.cross(f);
    Mat3d R;
    R << s.transpose(), u.transpose(), -f.transpose();
    Mat3d flip;  // rotation_matrix(pi, [1, 0, 0])
    flip << 1, 0, 0, 0, std::cos(M_PI), -std::sin(M_PI), 0, std::sin(M_PI), std::cos(M_PI);
    R = flip * R;
    for (int k = 0; k < numCyclo; ++k) {
      const double cyclo = linspaceEndpoint ? 2 * M_PI * k / (numCyclo - 1) : 2 * M_PI * k / numCyclo;
      Mat3d rz;
      rz << std::cos(-cyclo), -std::sin(-cyclo), 0, std::sin(-cyclo), std::cos(-cyclo), 0, 0, 0, 1;
      out.push_back(rz * R);
      if (out.size() >= maxEntries) return out;
    }
  }
  return out;
}

const Model& plate() {
  static const Model m = loadModel(std::filesystem::path(BINSYNTH_TEST_DATA) / "../scenes/models/plate.ply", {});
  return m;
}

template <class T>
std::vector<T> readNpy(const std::filesystem::path& f, const std::string& descr, const std::vector<size_t>& shape) {
  std::ifstream in(f, std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string h = npyHeader(descr, shape);
  EXPECT_EQ(all.substr(0, h.size()), h) << f;
  size_t n = 1;
  for (size_t d : shape) n *= d;
  EXPECT_EQ(all.size(), h.size() + n * sizeof(T)) << f;
  std::vector<T> v(n);
  std::memcpy(v.data(), all.data() + h.size(), std::min(all.size() - h.size(), n * sizeof(T)));
  return v;
}

}  // namespace

TEST(Codebook, GridCountsFollowTheFormulas) {
  for (int f : {1, 2, 3, 5, 8}) {
    EXPECT_EQ(icosphereViews(f).size(), size_t(10 * f * f + 2)) << f;
    const RotationGrid g = icosphereGrid(f);
    EXPECT_EQ(g.inPlane, static_cast<int>(std::lround(360.0 * f / 63.43)));
    EXPECT_EQ(g.rotations.size(), size_t(10 * f * f + 2) * g.inPlane);
  }
  for (int n : {1, 2, 3}) EXPECT_EQ(healpixGrid(n).rotations.size(), size_t(72 * n * n * n));
  EXPECT_EQ(aaeGrid().rotations.size(), 92232u);
}

TEST(Codebook, RotationsAreProperAndDistinct) {
  for (const RotationGrid& g : {icosphereGrid(4), healpixGrid(2), icosphereGrid(2, 12, true)}) {
    std::vector<Eigen::Quaterniond> q;
    for (const Mat3d& r : g.rotations) {
      EXPECT_LT((r * r.transpose() - Mat3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
      q.emplace_back(r);
    }
    double minSep = 1e9;
    for (size_t i = 0; i < q.size(); ++i)
      for (size_t j = i + 1; j < q.size(); ++j) minSep = std::min(minSep, 2 * std::acos(std::min(1.0, std::abs(q[i].dot(q[j])))));
    if (g.endpointQuirk) EXPECT_LT(minSep, 1e-6) << "the reference quirk duplicates the 2 pi endpoint";
    else EXPECT_GT(minSep, 1e-3) << g.type << ": duplicates";
  }
}

TEST(Codebook, BalancedGridCoveringRadiusMeetsThePromise) {
  for (int f : {3, 5}) {
    const RotationGrid g = icosphereGrid(f);
    const double bound = 209.0 / std::cbrt(double(g.rotations.size()));
    const double measured = measureCoveringRadiusDeg(g.rotations, 20000, 7);
    EXPECT_LE(measured, bound) << "f = " << f;
    EXPECT_GT(measured, 0.8 * bound) << "a far too small covering radius means the measurement is broken";
  }
}

TEST(Codebook, AaePresetMatchesTheReferenceConstruction) {
  const RotationGrid g = aaeGrid(false);
  const std::vector<Mat3d> ref = referenceAae(2562, 36, false, 36 * 300);
  for (size_t i = 0; i < ref.size(); ++i) ASSERT_LT((g.rotations[i] - ref[i]).cwiseAbs().maxCoeff(), 1e-12) << "entry " << i;
  const RotationGrid quirk = aaeGrid(true);
  const std::vector<Mat3d> refQ = referenceAae(2562, 36, true, 36 * 40);
  for (size_t i = 0; i < refQ.size(); ++i) ASSERT_LT((quirk.rotations[i] - refQ[i]).cwiseAbs().maxCoeff(), 1e-12) << "entry " << i;
}

TEST(Codebook, FourFoldSymmetryKeepsAQuarterWithoutHoles) {
  const RotationGrid g = icosphereGrid(4);
  SymmetrySpec spec;
  Mat4d s = Mat4d::Identity();
  s.topLeftCorner<3, 3>() = Eigen::AngleAxisd(M_PI / 2, Vec3d::UnitZ()).toRotationMatrix();
  spec.discrete.push_back(s);
  const auto group = symmetryGroup(spec);
  ASSERT_EQ(group.size(), 4u);
  const auto keep = reduceBySymmetry(g.rotations, group, 0.5 * g.predictedCoveringDeg);
  const double ratio = double(keep.size()) / g.rotations.size();
  EXPECT_GT(ratio, 0.25);
  EXPECT_LT(ratio, 0.35) << "about N/4 entries";
  std::vector<Mat3d> kept;
  for (size_t i : keep) kept.push_back(g.rotations[i]);
  const double full = measureCoveringRadiusDeg(g.rotations, 4000, 3);
  // Every rotation of the full grid is within the covering radius of a kept one, modulo S.
  double worst = 0;
  for (size_t i = 0; i < g.rotations.size(); i += 7) {
    double best = 1e9;
    for (const Mat3d& k : kept)
      for (const Mat3d& sym : group) best = std::min(best, rotationAngleDeg(g.rotations[i], k * sym));
    worst = std::max(worst, best);
  }
  EXPECT_LE(worst, full);
}

TEST(Codebook, FastCropsEqualTheNaiveRenderAndFollowTheCropRule) {
  EmbreeDevice dev;
  Scene scene;
  scene.models.push_back(std::make_shared<const Model>(plate()));
  EmbreeScene es(dev, scene);
  CodebookRenderSettings s;
  s.depth = true;
  const RotationGrid g = icosphereGrid(2);
  for (size_t i = 0; i < g.rotations.size(); i += 37) {
    const CodebookEntry fast = renderCodebookEntry(es, g.rotations[i], s), naive = renderCodebookEntryNaive(es, g.rotations[i], s);
    ASSERT_FALSE(fast.empty);
    EXPECT_EQ(fast.box, naive.box) << i;
    EXPECT_EQ(fast.bgr, naive.bgr) << i;
    EXPECT_EQ(fast.depth, naive.depth) << i;
    // Object centred; its larger side spans about 128 / 1.2 px.
    int xmin = 999, xmax = -1, ymin = 999, ymax = -1;
    for (int y = 0; y < 128; ++y)
      for (int x = 0; x < 128; ++x)
        if (fast.depth[y * 128 + x] > 0) xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y), ymax = std::max(ymax, y);
    const double larger = std::max(xmax - xmin + 1, ymax - ymin + 1);
    EXPECT_NEAR(larger, 128 / 1.2, 4.0) << i;
    // AAE rounding (w = x1 - x0, int() of the crop corner) shifts by up to ~2 source pixels.
    EXPECT_NEAR(0.5 * (xmin + xmax), 63.5, 4.5) << i;
    EXPECT_NEAR(0.5 * (ymin + ymax), 63.5, 4.5) << i;
  }
}

TEST(Codebook, SymmetricRotationsRenderTheSame) {
  // A box is symmetric under a half turn about its z axis: R and R S give the same crop.
  Model box;
  box.source = "box";
  box.parts.push_back({makeBox({30, 20, 10}), -1});
  EmbreeDevice dev;
  Scene scene;
  scene.models.push_back(std::make_shared<const Model>(box));
  EmbreeScene es(dev, scene);
  CodebookRenderSettings s;
  const Mat3d S = Eigen::AngleAxisd(M_PI, Vec3d::UnitZ()).toRotationMatrix();
  const RotationGrid g = icosphereGrid(2);
  for (size_t i = 0; i < g.rotations.size(); i += 53) {
    const CodebookEntry a = renderCodebookEntry(es, g.rotations[i], s), b = renderCodebookEntry(es, g.rotations[i] * S, s);
    int differing = 0;
    for (size_t p = 0; p < a.bgr.size(); ++p) differing += std::abs(int(a.bgr[p]) - int(b.bgr[p])) > 2;
    EXPECT_LE(differing, int(a.bgr.size() / 200)) << i << " (edge pixels may flip by float rounding)";
  }
}

TEST(Codebook, NpyFilesLoadBackAndMatchTheRenders) {
  TempDir d;
  CodebookSpec spec;
  spec.grid = icosphereGrid(1);
  spec.render.depth = true;
  spec.coveringProbes = 500;
  const auto model = std::make_shared<const Model>(plate());
  const CodebookStats st = buildCodebook(model, spec, d.path());
  const size_t N = spec.grid.rotations.size();
  ASSERT_EQ(st.entries, N);
  const auto rot = readNpy<double>(d.path() / "rotations.npy", "<f8", {N, 3, 3});
  const auto img = readNpy<uint8_t>(d.path() / "images.npy", "|u1", {N, 128, 128, 3});
  const auto box = readNpy<int32_t>(d.path() / "boxes.npy", "<i4", {N, 4});
  readNpy<float>(d.path() / "depth.npy", "<f4", {N, 128, 128});
  EXPECT_TRUE(std::filesystem::exists(d.path() / "codebook.json"));
  EXPECT_TRUE(std::filesystem::exists(d.path() / "contact_sheet.png"));
  EmbreeDevice dev;
  Scene scene;
  scene.models.push_back(model);
  EmbreeScene es(dev, scene);
  for (size_t i = 0; i < N; i += 29) {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) EXPECT_EQ(rot[i * 9 + a * 3 + b], spec.grid.rotations[i](a, b)) << "row-major";
    const CodebookEntry e = renderCodebookEntry(es, spec.grid.rotations[i], spec.render);
    EXPECT_TRUE(std::equal(e.bgr.begin(), e.bgr.end(), img.begin() + i * 128 * 128 * 3));
    for (int k = 0; k < 4; ++k) EXPECT_EQ(box[i * 4 + k], e.box[k]);
  }
}

}  // namespace binsynth

namespace binsynth {

// A continuous axis shrinks the grid to about one rotation per direction of the axis (the
// in-plane samples collapse), halved again by a flip, and every rotation is still within the
// full grid's covering radius of a kept one, modulo the symmetry (exact class distance).
TEST(Codebook, ContinuousSymmetryKeepsAboutOneRotationPerAxisDirection) {
  const RotationGrid g = icosphereGrid(4);
  const double full = measureCoveringRadiusDeg(g.rotations, 2000, 3);
  const Vec3d z = Vec3d::UnitZ();
  const Mat3d flipX = Eigen::AngleAxisd(M_PI, Vec3d::UnitX()).toRotationMatrix();
  for (const bool flip : {false, true}) {
    const auto keep = reduceByContinuousSymmetry(g.rotations, z, flip, g.predictedCoveringDeg);
    std::vector<Mat3d> kept;
    for (size_t i : keep) kept.push_back(g.rotations[i]);
    const double ratio = double(kept.size()) / g.rotations.size();
    const double perView = 1.0 / g.inPlane;  // one in-plane sample of each view
    EXPECT_LT(ratio, (flip ? 1.5 : 3.0) * perView) << "flip " << flip << ": kept " << kept.size() << " of " << g.rotations.size();
    EXPECT_GT(ratio, (flip ? 0.3 : 0.6) * perView) << "flip " << flip;
    const double covering = measureContinuousCoveringDeg(kept, z, flip ? &flipX : nullptr, 600, 5);
    EXPECT_LE(covering, full) << "flip " << flip;
  }
  // The class distance is exact: a rotation about the axis costs nothing, a tilt of the axis does.
  const Mat3d r = Eigen::AngleAxisd(0.4, Vec3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NEAR(continuousClassDistanceDeg(r, r * Eigen::AngleAxisd(1.3, z).toRotationMatrix(), z, nullptr), 0.0, 1e-5);
  EXPECT_NEAR(continuousClassDistanceDeg(r, r * Eigen::AngleAxisd(0.1, Vec3d::UnitX()).toRotationMatrix(), z, nullptr), 0.1 * 180 / M_PI, 1e-4);
  EXPECT_NEAR(continuousClassDistanceDeg(r, r * flipX, z, &flipX), 0.0, 1e-5);
}

}  // namespace binsynth
