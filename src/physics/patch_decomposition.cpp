#include "physics/patch_decomposition.h"

#include <algorithm>
#include <numeric>
#include <set>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "physics/collision_geometry.h"
#include "physics/convex_polytope.h"

namespace binsynth {

namespace {

using Tris = std::vector<uint32_t>;

struct Surface {
  const TriangleMesh& mesh;
  const MeshQuery& query;
  std::vector<Vec3d> normal, centroid;
  std::vector<double> area;
  explicit Surface(const TriangleMesh& m, const MeshQuery& q) : mesh(m), query(q) {
    for (const auto& t : m.triangles) {
      const Vec3d a = m.positions[t[0]].cast<double>(), b = m.positions[t[1]].cast<double>(), c = m.positions[t[2]].cast<double>();
      const Vec3d n = (b - a).cross(c - a);
      area.push_back(0.5 * n.norm());
      normal.push_back(n.norm() > 0 ? Vec3d(n.normalized()) : Vec3d::Zero());
      centroid.push_back((a + b + c) / 3.0);
    }
  }
};

// Edge-connected components of a triangle subset (shared vertices connect), in index order.
std::vector<Tris> components(const Surface& s, const Tris& tris) {
  std::vector<uint32_t> parent(tris.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<std::pair<uint32_t, uint32_t>> byVertex;  // (vertex, local triangle)
  for (uint32_t k = 0; k < tris.size(); ++k)
    for (uint32_t v : s.mesh.triangles[tris[k]]) byVertex.emplace_back(v, k);
  std::sort(byVertex.begin(), byVertex.end());
  for (size_t i = 1; i < byVertex.size(); ++i)
    if (byVertex[i].first == byVertex[i - 1].first) parent[find(byVertex[i].second)] = find(byVertex[i - 1].second);
  std::vector<Tris> out;
  std::vector<int> slot(tris.size(), -1);
  for (uint32_t k = 0; k < tris.size(); ++k) {
    const uint32_t r = find(k);
    if (slot[r] < 0) {
      slot[r] = static_cast<int>(out.size());
      out.emplace_back();
    }
    out[slot[r]].push_back(tris[k]);
  }
  return out;
}

Vec3d meanNormal(const Surface& s, const Tris& tris) {
  Vec3d n = Vec3d::Zero();
  for (uint32_t t : tris) n += s.area[t] * s.normal[t];
  return n;
}

// Two groups by normal direction (2-means on the sphere, seeded by the extremes).
std::pair<Tris, Tris> splitByNormal(const Surface& s, const Tris& tris) {
  const Vec3d mean = meanNormal(s, tris);
  auto farthest = [&](const Vec3d& from) {
    uint32_t best = tris[0];
    for (uint32_t t : tris)
      if (s.normal[t].dot(from) < s.normal[best].dot(from)) best = t;
    return s.normal[best];
  };
  Vec3d a = farthest(mean.norm() > 0 ? Vec3d(mean.normalized()) : s.normal[tris[0]]);
  Vec3d b = farthest(a);
  Tris ga, gb;
  for (int iter = 0; iter < 4; ++iter) {
    ga.clear();
    gb.clear();
    for (uint32_t t : tris) (s.normal[t].dot(a) >= s.normal[t].dot(b) ? ga : gb).push_back(t);
    if (ga.empty() || gb.empty()) break;
    const Vec3d na = meanNormal(s, ga), nb = meanNormal(s, gb);
    if (na.norm() > 0) a = na.normalized();
    if (nb.norm() > 0) b = nb.normalized();
  }
  return {ga, gb};
}

// Two halves of equal area across the principal axis of the triangle centroids.
std::pair<Tris, Tris> splitInSpace(const Surface& s, const Tris& tris) {
  double total = 0;
  Vec3d mean = Vec3d::Zero();
  for (uint32_t t : tris) {
    const double w = s.area[t] + 1e-12;
    total += w;
    mean += w * s.centroid[t];
  }
  mean /= total;
  Mat3d cov = Mat3d::Zero();
  for (uint32_t t : tris) {
    const Vec3d d = s.centroid[t] - mean;
    cov += (s.area[t] + 1e-12) * d * d.transpose();
  }
  const Vec3d axis = Eigen::SelfAdjointEigenSolver<Mat3d>(cov).eigenvectors().col(2);
  Tris sorted = tris;
  std::stable_sort(sorted.begin(), sorted.end(), [&](uint32_t a, uint32_t b) { return s.centroid[a].dot(axis) < s.centroid[b].dot(axis); });
  double acc = 0;
  size_t cut = 0;
  while (cut + 1 < sorted.size() && acc + s.area[sorted[cut]] + 1e-12 <= 0.5 * total) acc += s.area[sorted[cut++]] + 1e-12;
  cut = std::clamp<size_t>(cut, 1, sorted.size() - 1);
  return {Tris(sorted.begin(), sorted.begin() + cut), Tris(sorted.begin() + cut, sorted.end())};
}

std::vector<uint32_t> patchVertexIds(const Surface& s, const Tris& tris) {
  std::vector<uint32_t> ids;
  for (uint32_t t : tris)
    for (uint32_t v : s.mesh.triangles[t]) ids.push_back(v);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

std::vector<Vec3d> patchVertices(const Surface& s, const Tris& tris) {
  std::vector<Vec3d> pts;
  for (uint32_t v : patchVertexIds(s, tris)) pts.push_back(s.mesh.positions[v].cast<double>());
  return pts;
}

// How deep a slab may reach under the patch: 45 % of the thickness of material below its
// triangles along -n (rays from their centroids, at most 256 of them, evenly strided).
double slabDepth(const Surface& s, const Tris& tris, const Vec3d& n, double maxDepth) {
  double thickness = 2.0 * maxDepth / 0.45;
  const size_t stride = std::max<size_t>(1, tris.size() / 256);
  for (size_t k = 0; k < tris.size(); k += stride) {
    const uint32_t t = tris[k];
    if (!(s.area[t] > 0)) continue;
    thickness = std::min(thickness, s.query.firstHit(s.centroid[t], -n, 1e-3, thickness));
  }
  return std::min(maxDepth, 0.45 * thickness);
}

// How far the hull stands outside the render mesh: the largest distance to the surface of a
// face sample that is outside the mesh.
double hullExcess(const Surface& s, const ConvexPolytope& hull, double tolerance) {
  const double diag = hull.bounds.size().norm();
  const double spacing = std::clamp(diag / 16.0, 0.25, std::max(2.0, diag / 400.0));  // bounded count on huge parts
  double worst = 0;
  for (const Vec3d& p : samplePolytopeFaces(hull, spacing)) {
    const double d = s.query.distance(p);
    if (d <= std::max(worst, tolerance * 0.5)) continue;
    if (!s.query.inside(p)) worst = std::max(worst, d);
  }
  return worst;
}

struct Candidate {
  ConvexPiece piece;
  double excess = 0;
  size_t hullVertices = 0;
};

Candidate buildPiece(const Surface& s, const Tris& tris, const Vec3d& n, double depth, double tolerance) {
  std::vector<Vec3d> pts = patchVertices(s, tris);
  const size_t m = pts.size();
  for (size_t i = 0; i < m; ++i) pts.push_back(pts[i] - depth * n);
  const ConvexPolytope hull = convexPolytope(pts);
  Candidate c;
  c.piece = convexHullOf(hull.vertices);
  c.hullVertices = hull.vertices.size();
  c.excess = hullExcess(s, hull, tolerance);
  return c;
}

// Neighbouring pieces (their patches share a mesh vertex) are merged while the hull of both
// stays within the excess and vertex limits. The merged hull contains both, so the surface stays
// enclosed; what changes is fewer, solid pieces: the slabs under the faces of a thin leg become
// the leg. Greedy, in piece order, rounds until nothing merges (deterministic).
std::vector<ConvexPiece> mergePieces(const Surface& s, std::vector<ConvexPiece> pieces, const std::vector<std::vector<uint32_t>>& patchVerts,
                                     const PatchParams& params, PatchStats& st) {
  const size_t n = pieces.size();
  std::vector<std::vector<uint32_t>> piecesOfVertex(s.mesh.positions.size());
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t v : patchVerts[i]) piecesOfVertex[v].push_back(i);
  std::vector<std::set<uint32_t>> nbr(n);
  for (const auto& list : piecesOfVertex)
    for (uint32_t a : list)
      for (uint32_t b : list)
        if (a != b) nbr[a].insert(b);
  std::vector<bool> alive(n, true);
  for (bool merged = true; merged;) {
    merged = false;
    for (uint32_t i = 0; i < n; ++i) {
      if (!alive[i]) continue;
      for (auto it = nbr[i].begin(); it != nbr[i].end();) {
        const uint32_t j = *it;
        if (!alive[j] || j == i) {
          it = nbr[i].erase(it);
          continue;
        }
        std::vector<Vec3d> pts = pieces[i].points;
        pts.insert(pts.end(), pieces[j].points.begin(), pieces[j].points.end());
        ConvexPolytope hull;
        try {
          hull = convexPolytope(pts);
        } catch (const std::runtime_error&) {
          ++it;
          continue;
        }
        if (static_cast<int>(hull.vertices.size()) > params.maxHullVertices || hullExcess(s, hull, params.maxExcess) > params.maxExcess) {
          ++it;
          continue;
        }
        pieces[i] = convexHullOf(hull.vertices);
        alive[j] = false;
        ++st.merges;
        merged = true;
        for (uint32_t k : nbr[j])
          if (k != i && alive[k]) nbr[i].insert(k);
        it = nbr[i].begin();  // the neighbourhood changed: scan it again
      }
    }
  }
  std::vector<ConvexPiece> out;
  for (uint32_t i = 0; i < n; ++i)
    if (alive[i]) out.push_back(std::move(pieces[i]));
  return out;
}

}  // namespace

std::vector<ConvexPiece> patchDecomposition(const TriangleMesh& welded, const MeshQuery& query, const PatchParams& params, PatchStats* stats,
                                            const std::function<void(size_t, size_t, size_t)>& progress) {
  const Surface s(welded, query);
  const double cosMax = std::cos(params.maxNormalAngleDeg * M_PI / 180.0);
  PatchStats st;
  std::vector<ConvexPiece> pieces;
  Tris all(welded.triangles.size());
  std::iota(all.begin(), all.end(), 0u);
  std::vector<Tris> work = components(s, all);
  std::reverse(work.begin(), work.end());  // a stack: first component first
  size_t done = 0;
  std::vector<std::vector<uint32_t>> patchVerts;  // mesh vertices of each piece's patch
  auto push = [&](const std::pair<Tris, Tris>& halves) {
    ++st.splits;
    auto b = components(s, halves.second), a = components(s, halves.first);
    for (auto it = b.rbegin(); it != b.rend(); ++it) work.push_back(std::move(*it));
    for (auto it = a.rbegin(); it != a.rend(); ++it) work.push_back(std::move(*it));
  };
  while (!work.empty()) {
    Tris tris = std::move(work.back());
    work.pop_back();
    Vec3d n = meanNormal(s, tris);
    bool coneOk = n.norm() > 1e-12;
    if (coneOk) {
      n.normalize();
      for (uint32_t t : tris)
        if (s.area[t] > 0 && s.normal[t].dot(n) < cosMax) coneOk = false;
    }
    if (!coneOk && tris.size() > 1) {
      auto halves = splitByNormal(s, tris);
      if (halves.first.empty() || halves.second.empty()) halves = splitInSpace(s, tris);
      push(halves);
      continue;
    }
    if (!coneOk) n = Vec3d::UnitZ();  // a lone degenerate triangle: any slab direction covers it
    double depth = std::max(0.02, slabDepth(s, tris, n, params.maxDepth));
    Candidate c;
    try {
      c = buildPiece(s, tris, n, depth, params.maxExcess);
    } catch (const std::runtime_error&) {
      // Collinear points: a lone degenerate triangle, which lies on its neighbours' edges.
      done += tris.size();
      continue;
    }
    const bool tooLarge = static_cast<int>(c.hullVertices) > params.maxHullVertices;
    if ((c.excess > params.maxExcess || tooLarge) && tris.size() > 1) {
      push(splitInSpace(s, tris));
      continue;
    }
    // A single triangle whose slab pokes through thin material: a thinner slab.
    for (int k = 0; k < 6 && c.excess > params.maxExcess && depth > 0.02; ++k) {
      depth = std::max(0.02, depth / 2);
      c = buildPiece(s, tris, n, depth, params.maxExcess);
    }
    st.worstExcess = std::max(st.worstExcess, c.excess);
    pieces.push_back(std::move(c.piece));
    patchVerts.push_back(patchVertexIds(s, tris));
    done += tris.size();
    if (progress) progress(done, welded.triangles.size(), pieces.size());
  }
  st.patches = static_cast<int>(pieces.size());
  pieces = mergePieces(s, std::move(pieces), patchVerts, params, st);
  if (stats) *stats = st;
  return pieces;
}

}  // namespace binsynth
