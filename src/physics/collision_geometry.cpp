#include "physics/collision_geometry.h"

#include <HACD/hacdHACD.h>
#include <LinearMath/btConvexHullComputer.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstring>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"

namespace binsynth {
namespace fs = std::filesystem;

static TriangleMesh mergedMesh(const Model& model) {
  TriangleMesh all;
  for (const auto& part : model.parts) {
    const uint32_t base = static_cast<uint32_t>(all.positions.size());
    all.positions.insert(all.positions.end(), part.mesh.positions.begin(), part.mesh.positions.end());
    for (const auto& t : part.mesh.triangles) all.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  return all;
}

TriangleMesh weldVertices(const TriangleMesh& mesh) {
  TriangleMesh out;
  std::map<std::array<float, 3>, uint32_t> index;
  std::vector<uint32_t> remap(mesh.positions.size());
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const std::array<float, 3> key{mesh.positions[i].x(), mesh.positions[i].y(), mesh.positions[i].z()};
    auto [it, inserted] = index.emplace(key, static_cast<uint32_t>(out.positions.size()));
    if (inserted) out.positions.push_back(mesh.positions[i]);
    remap[i] = it->second;
  }
  for (const auto& t : mesh.triangles) {
    const std::array<uint32_t, 3> r{remap[t[0]], remap[t[1]], remap[t[2]]};
    if (r[0] != r[1] && r[1] != r[2] && r[0] != r[2]) out.triangles.push_back(r);
  }
  return out;
}

double meshVolume(const TriangleMesh& mesh) {
  double v = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3d a = mesh.positions[t[0]].cast<double>(), b = mesh.positions[t[1]].cast<double>(), c = mesh.positions[t[2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

// Hull of points; calls tet(c0, a, b, c) for a fan of tetrahedra from the vertex centroid c0
// over every face, which together fill the hull exactly once.
template <class F>
static std::vector<Vec3d> hullTetrahedra(const std::vector<Vec3d>& points, F tet) {
  if (points.size() < 4) throw std::runtime_error("a convex hull needs at least 4 points");
  btConvexHullComputer hc;
  hc.compute(points.data()->data(), sizeof(Vec3d), static_cast<int>(points.size()), 0, 0);
  if (hc.vertices.size() < 4 || hc.faces.size() < 4) throw std::runtime_error("the points are flat: no convex volume");
  std::vector<Vec3d> verts;
  for (int i = 0; i < hc.vertices.size(); ++i) verts.emplace_back(hc.vertices[i].x(), hc.vertices[i].y(), hc.vertices[i].z());
  Vec3d c0 = Vec3d::Zero();
  for (const auto& v : verts) c0 += v;
  c0 /= double(verts.size());
  for (int f = 0; f < hc.faces.size(); ++f) {
    const btConvexHullComputer::Edge* first = &hc.edges[hc.faces[f]];
    const Vec3d& a = verts[first->getSourceVertex()];
    for (const btConvexHullComputer::Edge* e = first->getNextEdgeOfFace(); e->getTargetVertex() != first->getSourceVertex();
         e = e->getNextEdgeOfFace())
      tet(c0, a, verts[e->getSourceVertex()], verts[e->getTargetVertex()]);
  }
  return verts;
}

HullMass hullMassProperties(const std::vector<Vec3d>& points) {
  HullMass m;
  hullTetrahedra(points, [&](const Vec3d& c0, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
    const double v = std::abs((a - c0).dot((b - c0).cross(c - c0))) / 6.0;
    const Vec3d s = c0 + a + b + c;
    m.volume += v;
    m.centroid += v * s / 4.0;
    // Second moment of a tetrahedron: V/20 (sum x_i x_i^T + (sum x_i)(sum x_i)^T).
    m.secondMoment += v / 20.0 * (c0 * c0.transpose() + a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  });
  if (m.volume > 0) m.centroid /= m.volume;
  return m;
}

ConvexPiece convexHullOf(const std::vector<Vec3d>& points) {
  ConvexPiece piece;
  piece.points = hullTetrahedra(points, [&](const Vec3d& c0, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
    piece.volume += std::abs((a - c0).dot((b - c0).cross(c - c0))) / 6.0;
  });
  return piece;
}

// Keeps at most n hull points: farthest-point sampling from the extreme points, so the
// simplified hull keeps the part's extent and flat faces' corners (btShapeHull lost them).
static ConvexPiece simplifyHull(const ConvexPiece& piece, int n) {
  if (static_cast<int>(piece.points.size()) <= n) return piece;
  const auto& p = piece.points;
  std::vector<size_t> chosen;
  std::vector<double> dist(p.size(), std::numeric_limits<double>::infinity());
  // Start with the extreme points along the axes (ties broken by index: deterministic).
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2) {
      size_t best = 0;
      for (size_t i = 1; i < p.size(); ++i)
        if (sign * p[i][axis] > sign * p[best][axis]) best = i;
      if (std::find(chosen.begin(), chosen.end(), best) == chosen.end()) chosen.push_back(best);
    }
  auto update = [&](size_t c) {
    for (size_t i = 0; i < p.size(); ++i) dist[i] = std::min(dist[i], (p[i] - p[c]).squaredNorm());
  };
  for (size_t c : chosen) update(c);
  while (static_cast<int>(chosen.size()) < n) {
    const size_t far = static_cast<size_t>(std::max_element(dist.begin(), dist.end()) - dist.begin());
    if (dist[far] <= 0) break;
    chosen.push_back(far);
    update(far);
  }
  std::sort(chosen.begin(), chosen.end());
  std::vector<Vec3d> pts;
  for (size_t c : chosen) pts.push_back(p[c]);
  return convexHullOf(pts);
}

static std::vector<Vec3d> allPoints(const TriangleMesh& m) {
  std::vector<Vec3d> pts;
  for (const auto& v : m.positions) pts.push_back(v.cast<double>());
  return pts;
}

static uint64_t fnv(const void* data, size_t n, uint64_t h = 0xcbf29ce484222325ull) {
  const auto* b = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ull;
  return h;
}

static std::string cacheKey(const TriangleMesh& mesh, const DecompositionParams& p) {
  uint64_t h = fnv(mesh.positions.data(), mesh.positions.size() * sizeof(Vec3f));
  h = fnv(mesh.triangles.data(), mesh.triangles.size() * sizeof(mesh.triangles[0]), h);
  const std::string params = fmt::format("v1|{}|{}|{}", p.concavity, p.maxPieces, p.maxVerticesPerHull);
  h = fnv(params.data(), params.size(), h);
  return fmt::format("{:016x}", h);
}

static bool readCache(const fs::path& file, std::vector<ConvexPiece>& pieces) {
  std::ifstream in(file);
  if (!in) return false;
  std::string magic;
  size_t n = 0;
  if (!(in >> magic >> n) || magic != "binsynth-hulls-v1") return false;
  for (size_t i = 0; i < n; ++i) {
    ConvexPiece p;
    size_t m = 0;
    if (!(in >> p.volume >> m)) return false;
    p.points.resize(m);
    for (auto& v : p.points)
      if (!(in >> v.x() >> v.y() >> v.z())) return false;
    pieces.push_back(std::move(p));
  }
  return true;
}

static void writeCache(const fs::path& file, const std::vector<ConvexPiece>& pieces) {
  std::ostringstream out;
  out.precision(17);
  out << "binsynth-hulls-v1 " << pieces.size() << "\n";
  for (const auto& p : pieces) {
    out << p.volume << " " << p.points.size() << "\n";
    for (const auto& v : p.points) out << v.x() << " " << v.y() << " " << v.z() << "\n";
  }
  ensureDirectory(file.parent_path());
  writeTextFileAtomically(file, out.str());
}

static std::vector<ConvexPiece> decomposeHacd(const TriangleMesh& welded, const DecompositionParams& params) {
  std::vector<HACD::Vec3<HACD::Real>> pts;
  std::vector<HACD::Vec3<long>> tris;
  for (const auto& v : welded.positions) pts.emplace_back(v.x(), v.y(), v.z());
  for (const auto& t : welded.triangles) tris.emplace_back(long(t[0]), long(t[1]), long(t[2]));
  HACD::HACD hacd;
  hacd.SetPoints(pts.data());
  hacd.SetNPoints(pts.size());
  hacd.SetTriangles(tris.data());
  hacd.SetNTriangles(tris.size());
  hacd.SetCompacityWeight(0.1);
  hacd.SetVolumeWeight(0.0);
  hacd.SetNClusters(1);
  hacd.SetNVerticesPerCH(static_cast<size_t>(params.maxVerticesPerHull));
  hacd.SetConcavity(params.concavity);
  hacd.SetAddExtraDistPoints(false);
  hacd.SetAddNeighboursDistPoints(false);
  hacd.SetAddFacesPoints(false);
  if (!hacd.Compute()) throw std::runtime_error("HACD convex decomposition failed");
  std::vector<ConvexPiece> pieces;
  for (size_t c = 0; c < hacd.GetNClusters(); ++c) {
    std::vector<HACD::Vec3<HACD::Real>> cp(hacd.GetNPointsCH(c));
    std::vector<HACD::Vec3<long>> ct(hacd.GetNTrianglesCH(c));
    hacd.GetCH(c, cp.data(), ct.data());
    std::vector<Vec3d> p;
    for (const auto& v : cp) p.emplace_back(v.X(), v.Y(), v.Z());
    try {
      pieces.push_back(simplifyHull(convexHullOf(p), params.maxVerticesPerHull));
    } catch (const std::runtime_error&) {
      // A flat cluster adds no volume; its neighbours cover it.
    }
  }
  // Most significant pieces first; drop the smallest beyond the limit (they are slivers).
  std::stable_sort(pieces.begin(), pieces.end(), [](const ConvexPiece& a, const ConvexPiece& b) { return a.volume > b.volume; });
  if (static_cast<int>(pieces.size()) > params.maxPieces) pieces.resize(params.maxPieces);
  return pieces;
}

CollisionGeometry buildCollisionGeometry(const Model& model, CollisionMethod method, const DecompositionParams& params,
                                         const fs::path& cacheDir) {
  const TriangleMesh welded = weldVertices(mergedMesh(model));
  CollisionGeometry g;
  g.meshVolume = meshVolume(welded);
  if (!(g.meshVolume > 0))
    throw InputError(model.source + ": the mesh is not closed or faces inwards (volume " + fmt::format("{:.4g}", g.meshVolume) +
                     " mm^3); physics needs a closed, outward-facing surface or a collision mesh ('collision_mesh')");
  ConvexPiece hull;
  try {
    hull = convexHullOf(allPoints(welded));
  } catch (const std::runtime_error& e) {
    throw InputError(model.source + ": cannot build a convex hull for physics: " + e.what());
  }
  g.hullVolume = hull.volume;
  const bool decompose = method == CollisionMethod::Decompose ||
                         (method == CollisionMethod::Auto && g.meshVolume / g.hullVolume < params.autoConvexity);
  if (!decompose) {
    g.method = "hull";
    g.pieces.push_back(simplifyHull(hull, params.maxVerticesPerHull));
    return g;
  }
  g.method = "decomposition";
  const fs::path cacheFile = cacheDir.empty() ? fs::path() : cacheDir / (cacheKey(welded, params) + ".hulls");
  if (!cacheFile.empty() && readCache(cacheFile, g.pieces)) {
    g.fromCache = true;
    return g;
  }
  g.pieces = decomposeHacd(welded, params);
  if (g.pieces.empty()) throw InputError(model.source + ": convex decomposition produced no pieces");
  if (!cacheFile.empty()) {
    try {
      writeCache(cacheFile, g.pieces);
    } catch (const std::exception& e) {
      spdlog::warn("cannot cache the convex decomposition in {}: {}", cacheFile.string(), e.what());
    }
  }
  return g;
}

CollisionGeometry collisionFromComponents(const Model& collisionModel) {
  const TriangleMesh welded = weldVertices(mergedMesh(collisionModel));
  // Union-find over triangle vertices: each connected component is one convex piece.
  std::vector<uint32_t> parent(welded.positions.size());
  std::iota(parent.begin(), parent.end(), 0u);
  std::function<uint32_t(uint32_t)> find = [&](uint32_t x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
  for (const auto& t : welded.triangles) {
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
  }
  std::map<uint32_t, std::vector<Vec3d>> comps;
  for (uint32_t i = 0; i < welded.positions.size(); ++i) comps[find(i)].push_back(welded.positions[i].cast<double>());
  CollisionGeometry g;
  g.method = "collision_mesh";
  g.meshVolume = meshVolume(welded);
  for (const auto& [root, pts] : comps) {
    try {
      g.pieces.push_back(convexHullOf(pts));
    } catch (const std::runtime_error& e) {
      throw InputError(collisionModel.source + ": a component of the collision mesh has no volume: " + e.what());
    }
  }
  return g;
}

}  // namespace binsynth
