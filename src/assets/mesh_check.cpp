#include "assets/mesh_check.h"

#include <cmath>

namespace binsynth {

static bool isDegenerate(const TriangleMesh& m, const std::array<uint32_t, 3>& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const Vec3d a = m.positions[t[0]].cast<double>(), b = m.positions[t[1]].cast<double>(), c = m.positions[t[2]].cast<double>();
  const double area2 = (b - a).cross(c - a).norm();
  const double scale = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
  // Zero area relative to the triangle's own size (a sliver at float precision counts).
  return !(area2 > 1e-12 * scale) || scale == 0.0;
}

MeshReport checkMesh(const TriangleMesh& mesh) {
  MeshReport r;
  r.empty = mesh.positions.empty() || mesh.triangles.empty();
  for (const auto& p : mesh.positions)
    if (!p.allFinite()) ++r.nonFiniteVertices;
  const size_t nv = mesh.positions.size();
  for (const auto& t : mesh.triangles) {
    if (t[0] >= nv || t[1] >= nv || t[2] >= nv) {
      ++r.outOfRangeTriangles;
      continue;
    }
    if (mesh.positions[t[0]].allFinite() && mesh.positions[t[1]].allFinite() && mesh.positions[t[2]].allFinite() &&
        isDegenerate(mesh, t))
      ++r.degenerateTriangles;
  }
  for (const auto& n : mesh.normals)
    if (!n.allFinite() || n.squaredNorm() < 1e-12f) ++r.badNormals;
  return r;
}

std::string MeshReport::describe() const {
  std::string s;
  auto add = [&](const std::string& part) { s += (s.empty() ? "" : "; ") + part; };
  if (empty) add("the mesh has no triangles");
  if (nonFiniteVertices) add(std::to_string(nonFiniteVertices) + " vertices with NaN or infinite coordinates");
  if (outOfRangeTriangles) add(std::to_string(outOfRangeTriangles) + " triangles with vertex indices out of range");
  if (degenerateTriangles) add(std::to_string(degenerateTriangles) + " degenerate triangles (repeated vertex or zero area)");
  return s;
}

size_t dropDegenerateTriangles(TriangleMesh& mesh) {
  const size_t before = mesh.triangles.size();
  std::vector<std::array<uint32_t, 3>> kept;
  kept.reserve(before);
  for (const auto& t : mesh.triangles)
    if (!isDegenerate(mesh, t)) kept.push_back(t);
  mesh.triangles.swap(kept);
  return before - mesh.triangles.size();
}

void computeVertexNormals(TriangleMesh& mesh) {
  std::vector<Vec3d> acc(mesh.positions.size(), Vec3d::Zero());
  for (const auto& t : mesh.triangles) {
    const Vec3d a = mesh.positions[t[0]].cast<double>(), b = mesh.positions[t[1]].cast<double>(), c = mesh.positions[t[2]].cast<double>();
    const Vec3d n = (b - a).cross(c - a);  // length = 2 * area: area weighting for free
    for (uint32_t i : t) acc[i] += n;
  }
  mesh.normals.resize(mesh.positions.size());
  for (size_t i = 0; i < acc.size(); ++i) {
    const double len = acc[i].norm();
    mesh.normals[i] = len > 0 ? (acc[i] / len).cast<float>() : Vec3f(0, 0, 1);
  }
}

}  // namespace binsynth
