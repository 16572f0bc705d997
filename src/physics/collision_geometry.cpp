#include "physics/collision_geometry.h"

#include "core/hash.h"

#include <LinearMath/btConvexHullComputer.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>

#include <cstring>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "physics/part_surface.h"

namespace binsynth {
namespace fs = std::filesystem;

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

HullMass meshMassProperties(const TriangleMesh& mesh) {
  HullMass m;
  for (const auto& t : mesh.triangles) {
    const Vec3d a = mesh.positions[t[0]].cast<double>(), b = mesh.positions[t[1]].cast<double>(), c = mesh.positions[t[2]].cast<double>();
    // Signed tetrahedron (origin, a, b, c); the signs add up to the enclosed solid.
    const double v = a.dot(b.cross(c)) / 6.0;
    const Vec3d sum = a + b + c;
    m.volume += v;
    m.centroid += v * sum / 4.0;
    m.secondMoment += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
  }
  if (m.volume > 0) m.centroid /= m.volume;
  return m;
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


static std::string cacheKey(const TriangleMesh& mesh, const DecompositionParams& p) {
  uint64_t h = fnv1a64(mesh.positions.data(), mesh.positions.size() * sizeof(Vec3f));
  h = fnv1a64(mesh.triangles.data(), mesh.triangles.size() * sizeof(mesh.triangles[0]), h);
  const PatchParams& q = p.patches;
  const std::string params = fmt::format("patches-v1|{}|{}|{}|{}", q.maxExcess, q.maxDepth, q.maxNormalAngleDeg, q.maxHullVertices);
  h = fnv1a64(params, h);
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

namespace {

using Clock = std::chrono::steady_clock;

// The fewest hull points (from maxVertices up, doubling) whose hull still encloses the surface.
std::vector<ConvexPiece> enclosingHull(const ConvexPiece& hull, const PartSurface& surface, const DecompositionParams& params, Coverage& cov) {
  for (int n = params.maxVerticesPerHull;; n *= 2) {
    std::vector<ConvexPiece> pieces{simplifyHull(hull, n)};
    cov = measureCoverage(pieces, surface.samples, params.coverageTolerance);
    if (cov.ok() || n >= static_cast<int>(hull.points.size())) return pieces;
  }
}

std::vector<ConvexPiece> decompose(const Model& model, const TriangleMesh& welded, const PartSurface& surface, const PatchParams& params) {
  auto last = Clock::now();
  PatchStats stats;
  auto progress = [&](size_t done, size_t total, size_t pieces) {
    if (std::chrono::duration<double>(Clock::now() - last).count() < 2.0) return;
    last = Clock::now();
    spdlog::info("{}: decomposing for collision, {} of {} triangles, {} pieces", model.source, done, total, pieces);
  };
  std::vector<ConvexPiece> pieces = patchDecomposition(welded, surface.query, params, &stats, progress);
  spdlog::debug("{}: {} patches after {} splits, {} pieces after {} merges, largest excess {:.3f} mm", model.source, stats.patches, stats.splits,
                pieces.size(), stats.merges, stats.worstExcess);
  return pieces;
}

void requireCoverage(const std::string& source, const std::string& what, const Coverage& c) {
  if (c.ok()) return;
  throw InputError(fmt::format("{}: {} leave {:.2f} % of the render surface more than {} mm outside (worst {:.2f} mm); "
                               "the drop would let render meshes interpenetrate",
                               source, what, 100.0 * c.outsideShare(), c.tolerance, c.worst));
}

void logGeometry(const Model& model, const CollisionGeometry& g) {
  spdlog::info("{}: {} collision piece(s) ({}{}) in {:.2f} s; surface outside the pieces: {:.3f} % beyond {} mm, worst {:.3f} mm", model.source,
               g.pieces.size(), g.method, g.fromCache ? ", cached" : "", g.seconds, 100.0 * g.coverage.outsideShare(), g.coverage.tolerance,
               g.coverage.worst);
}

}  // namespace

CollisionGeometry buildCollisionGeometry(const Model& model, const PartSurface& surface, CollisionMethod method, const DecompositionParams& params,
                                         const fs::path& cacheDir) {
  const auto t0 = Clock::now();
  const TriangleMesh& welded = surface.query.mesh();
  CollisionGeometry g;
  g.meshVolume = meshVolume(welded);
  if (!(g.meshVolume > 0))
    throw InputError(model.source + ": the mesh is not closed or faces inwards (volume " + fmt::format("{:.4g}", g.meshVolume) +
                     " mm^3); physics needs a closed, outward-facing surface or a collision mesh ('collision_mesh')");
  g.mass = meshMassProperties(welded);
  ConvexPiece hull;
  try {
    hull = convexHullOf(allPoints(welded));
  } catch (const std::runtime_error& e) {
    throw InputError(model.source + ": cannot build a convex hull for physics: " + e.what());
  }
  g.hullVolume = hull.volume;
  const bool decomposeIt = method == CollisionMethod::Decompose ||
                           (method == CollisionMethod::Auto && g.meshVolume / g.hullVolume < params.autoConvexity);
  if (!decomposeIt) {
    g.method = "hull";
    g.pieces = enclosingHull(hull, surface, params, g.coverage);
  } else {
    g.method = "patches";
    const fs::path cacheFile = cacheDir.empty() ? fs::path() : cacheDir / (cacheKey(welded, params) + ".hulls");
    if (!cacheFile.empty() && readCache(cacheFile, g.pieces) && !g.pieces.empty()) {
      g.coverage = measureCoverage(g.pieces, surface.samples, params.coverageTolerance);
      g.fromCache = g.coverage.ok();
      if (!g.fromCache) spdlog::warn("{}: cached collision pieces {} do not enclose the mesh: rebuilding", model.source, cacheFile.string());
    }
    if (!g.fromCache) {
      g.pieces = decompose(model, welded, surface, params.patches);
      if (g.pieces.empty()) throw InputError(model.source + ": the decomposition produced no pieces");
      g.coverage = measureCoverage(g.pieces, surface.samples, params.coverageTolerance);
      if (!cacheFile.empty() && g.coverage.ok()) {
        try {
          writeCache(cacheFile, g.pieces);
        } catch (const std::exception& e) {
          spdlog::warn("cannot cache the collision pieces in {}: {}", cacheFile.string(), e.what());
        }
      }
    }
  }
  requireCoverage(model.source, "the collision pieces", g.coverage);
  g.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  logGeometry(model, g);
  return g;
}

CollisionGeometry collisionFromComponents(const Model& collisionModel, const Model& renderModel, const PartSurface& surface, double tolerance) {
  const auto t0 = Clock::now();
  const TriangleMesh welded = weldedSurface(collisionModel);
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
  g.meshVolume = meshVolume(surface.query.mesh());
  g.mass = meshMassProperties(surface.query.mesh());
  if (!(g.mass.volume > 0)) g.mass = meshMassProperties(welded);  // an open render mesh: the collision mesh's solid
  for (const auto& [root, pts] : comps) {
    try {
      g.pieces.push_back(convexHullOf(pts));
    } catch (const std::runtime_error& e) {
      throw InputError(collisionModel.source + ": a component of the collision mesh has no volume: " + e.what());
    }
  }
  g.coverage = measureCoverage(g.pieces, surface.samples, tolerance);
  requireCoverage(renderModel.source, "the pieces of " + collisionModel.source, g.coverage);
  g.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  logGeometry(renderModel, g);
  return g;
}

}  // namespace binsynth
