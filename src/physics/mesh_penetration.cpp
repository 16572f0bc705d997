#include "physics/mesh_penetration.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <memory>

#include "physics/bin_boxes.h"

namespace binsynth {

namespace {

Aabb3d worldBounds(const Aabb3d& model, const Rigid3d& worldFromModel) {
  Aabb3d w;
  for (int c = 0; c < 8; ++c) w.extend(worldFromModel * model.corner(c));
  return w;
}

bool overlaps(const Aabb3d& a, const Aabb3d& b) { return (a.lo.array() <= b.hi.array()).all() && (b.lo.array() <= a.hi.array()).all(); }

bool contains(const Aabb3d& box, const Vec3d& p) { return (p.array() >= box.lo.array()).all() && (p.array() <= box.hi.array()).all(); }

Aabb3d intersection(const Aabb3d& a, const Aabb3d& b) {
  Aabb3d r;
  r.lo = a.lo.cwiseMax(b.lo);
  r.hi = a.hi.cwiseMin(b.hi);
  return r;
}

// The vertices of the overlap volume of two polyhedra are the crossings of either's edges with
// the other's surface and either's vertices inside the other: their box bounds every surface
// point of one that lies inside the other. `from` posed by targetFromFrom; target frame.
void overlapCorners(const PartSurface& from, const PartSurface& target, const Rigid3d& targetFromFrom, const Aabb3d& region, Aabb3d& corners) {
  std::vector<Vec3d> hits;
  for (const auto& e : from.edges) {
    const Vec3d a = targetFromFrom * e[0], b = targetFromFrom * e[1];
    Aabb3d eb;
    eb.extend(a);
    eb.extend(b);
    if (overlaps(eb, region)) target.query.segmentCrossings(a, b, hits);
  }
  for (const Vec3d& v : from.vertices) {
    const Vec3d p = targetFromFrom * v;
    if (contains(region, p) && target.query.inside(p)) hits.push_back(p);
  }
  for (const Vec3d& h : hits) corners.extend(h);
}

// Directions a part may be pushed out along: the 26 of a 3x3x3 grid.
const std::vector<Vec3d>& pushDirections() {
  static const std::vector<Vec3d> dirs = [] {
    std::vector<Vec3d> d;
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z)
          if (x || y || z) d.push_back(Vec3d(x, y, z).normalized());
    return d;
  }();
  return dirs;
}

// Samples of `from` inside `target`, in the target frame.
std::vector<Vec3d> samplesInside(const PartSurface& from, const PartSurface& target, const Rigid3d& targetFromFrom, const Aabb3d& region) {
  std::vector<Vec3d> in;
  if (region.empty()) return in;
  const Aabb3d regionInFrom = worldBounds(region, targetFromFrom.inverse(Eigen::Isometry));  // a cheap first cut
  for (const Vec3d& s : from.samples) {
    if (!contains(regionInFrom, s)) continue;
    const Vec3d p = targetFromFrom * s;
    if (contains(region, p) && target.query.inside(p)) in.push_back(p);
  }
  return in;
}

// The farthest any of `points` (inside `target`) must travel along u to leave it.
double farthestExit(const PartSurface& target, const std::vector<Vec3d>& points, const Vec3d& u, size_t stride = 1) {
  double e = 0;
  for (size_t i = 0; i < points.size(); i += stride) e = std::max(e, target.query.firstHit(points[i], u, 0.0, 1e6));
  return e;
}

// The overlap of two boxes with a margin, in A's frame.
Aabb3d sharedRegion(const PartSurface& a, const PartSurface& b, const Rigid3d& aFromB) {
  Aabb3d r = intersection(a.query.bounds(), worldBounds(b.query.bounds(), aFromB));
  r.lo.array() -= 1e-3;
  r.hi.array() += 1e-3;
  return r;
}

// Depth of the part's samples inside the five bin boxes.
double binBoxDepth(const PartSurface& s, const Rigid3d& worldFromModel, const std::vector<BoxPiece>& boxes, const Aabb3d& partWorld) {
  double depth = 0;
  for (const BoxPiece& box : boxes) {
    Aabb3d bb;
    const Vec3d reach = box.rotation.cwiseAbs() * box.halfExtents;  // the turned box's world bounds
    bb.lo = box.center - reach;
    bb.hi = box.center + reach;
    if (!overlaps(bb, partWorld)) continue;
    // The depth below a box face is linear along the part's triangles, so its maximum is at a
    // vertex (exact while a part is less than half a wall deep).
    for (const Vec3d& m : s.vertices) {
      const Vec3d p = worldFromModel * m;
      const Vec3d inside = box.halfExtents - (box.rotation.transpose() * (p - box.center)).cwiseAbs();
      depth = std::max(depth, inside.minCoeff());
    }
  }
  return depth;
}

}  // namespace

double meshPairPenetration(const PartSurface& a, const PartSurface& b, const Rigid3d& aFromB) {
  const Rigid3d bFromA = aFromB.inverse(Eigen::Isometry);
  const Aabb3d inA = sharedRegion(a, b, aFromB);
  if (inA.empty()) return 0;
  const Aabb3d inB = sharedRegion(b, a, bFromA);
  // The overlap volume's box, in A's frame; empty when the parts do not overlap at all.
  Aabb3d overlapA, overlapB;
  overlapCorners(b, a, aFromB, inA, overlapA);
  overlapCorners(a, b, bFromA, inB, overlapB);
  if (!overlapB.empty()) {
    const Aabb3d o = worldBounds(overlapB, aFromB);
    overlapA.extend(o.lo);
    overlapA.extend(o.hi);
  }
  if (overlapA.empty()) return 0;
  overlapA = intersection(overlapA, inA);
  overlapA.lo.array() -= 1e-3;
  overlapA.hi.array() += 1e-3;
  const Aabb3d overlapInB = worldBounds(overlapA, bFromA);
  // Push B out of A along u (A's frame): B's samples inside A must exit A along u, and A's
  // samples inside B must exit B along -u (B's frame). The depth is the shortest such push: the
  // direction is chosen on at most 64 samples of each side, then measured on all of them (so
  // the depth reported is never below the shortest push over the 26 directions).
  const std::vector<Vec3d> bInA = samplesInside(b, a, aFromB, overlapA), aInB = samplesInside(a, b, bFromA, overlapInB);
  if (bInA.empty() && aInB.empty()) return 0;
  const size_t strideA = std::max<size_t>(1, bInA.size() / 64), strideB = std::max<size_t>(1, aInB.size() / 64);
  auto push = [&](const Vec3d& u, size_t sa, size_t sb) {
    return std::max(farthestExit(a, bInA, u, sa), farthestExit(b, aInB, bFromA.linear() * -u, sb));
  };
  const Vec3d* best = nullptr;
  double bestPush = std::numeric_limits<double>::infinity();
  for (const Vec3d& u : pushDirections()) {
    const double d = push(u, strideA, strideB);
    if (d < bestPush) {
      bestPush = d;
      best = &u;
    }
  }
  return strideA == 1 && strideB == 1 ? bestPush : push(*best, 1, 1);
}

MeshPenetrationReport measureMeshPenetration(const std::vector<const PartSurface*>& surfaceOf, const std::vector<Rigid3d>& worldFromModel,
                                             const BinSpec& bin, double reportAbove, const PartSurface* binSurface) {
  const size_t n = worldFromModel.size();
  MeshPenetrationReport rep;
  rep.partBin.assign(n, 0.0);
  std::vector<Aabb3d> box(n);
  for (size_t i = 0; i < n; ++i) box[i] = worldBounds(surfaceOf[i]->query.bounds(), worldFromModel[i]);
  std::vector<std::pair<int, int>> pairs;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      if (overlaps(box[i], box[j])) pairs.emplace_back(int(i), int(j));
  std::vector<double> depth(pairs.size(), 0.0);
  tbb::parallel_for(size_t(0), pairs.size(), [&](size_t k) {
    const auto [i, j] = pairs[k];
    const Rigid3d iFromJ = worldFromModel[i].inverse(Eigen::Isometry) * worldFromModel[j];
    depth[k] = meshPairPenetration(*surfaceOf[i], *surfaceOf[j], iFromJ);
  });
  // The bin: its five boxes, or a user mesh as one more surface at the world origin.
  std::unique_ptr<PartSurface> ownBinSurface;
  if (bin.mesh && !binSurface) {
    ownBinSurface = std::make_unique<PartSurface>(weldedSurface(*bin.mesh), surfaceOf.empty() ? 0.25 : surfaceOf[0]->spacing);
    binSurface = ownBinSurface.get();
  }
  const std::vector<BoxPiece> boxes = bin.mesh ? std::vector<BoxPiece>{} : binBoxes(bin);
  tbb::parallel_for(size_t(0), n, [&](size_t i) {
    rep.partBin[i] = bin.mesh ? meshPairPenetration(*binSurface, *surfaceOf[i], worldFromModel[i])
                                : binBoxDepth(*surfaceOf[i], worldFromModel[i], boxes, box[i]);
  });
  rep.closePairs = static_cast<int>(pairs.size());
  for (size_t k = 0; k < pairs.size(); ++k) {
    const auto [i, j] = pairs[k];
    rep.maxPartPart = std::max(rep.maxPartPart, depth[k]);
    if (depth[k] > reportAbove) rep.overlaps.emplace_back(i, j, depth[k]);
  }
  for (double d : rep.partBin) rep.maxPartBin = std::max(rep.maxPartBin, d);
  if (!depth.empty()) {
    std::vector<double> sorted = depth;
    const size_t q = std::min(sorted.size() - 1, static_cast<size_t>(std::ceil(0.99 * double(sorted.size()))) - 1);
    std::nth_element(sorted.begin(), sorted.begin() + q, sorted.end());
    rep.p99PartPart = sorted[q];
  }
  return rep;
}

}  // namespace binsynth
