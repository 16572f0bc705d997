#include "physics/part_surface.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "physics/collision_geometry.h"

namespace binsynth {

std::vector<Vec3d> sampleSurface(const TriangleMesh& mesh, double spacing) {
  std::vector<Vec3d> out;
  for (const auto& t : mesh.triangles) {
    const Vec3d a = mesh.positions[t[0]].cast<double>(), b = mesh.positions[t[1]].cast<double>(), c = mesh.positions[t[2]].cast<double>();
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = std::max(1, static_cast<int>(std::ceil(longest / spacing)));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) out.push_back(a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n));
  }
  return out;
}

TriangleMesh weldedSurface(const Model& model) {
  TriangleMesh all;
  for (const auto& part : model.parts) {
    const uint32_t base = static_cast<uint32_t>(all.positions.size());
    all.positions.insert(all.positions.end(), part.mesh.positions.begin(), part.mesh.positions.end());
    for (const auto& t : part.mesh.triangles) all.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  return weldVertices(all);
}

// The spacing actually used: the one asked for, or coarser where the surface is so large (a
// huge part, or one in the wrong units) that it would need more than kMaxSamples points.
constexpr double kMaxSamples = 2e6;
static double effectiveSpacing(const TriangleMesh& mesh, double spacing) {
  double area = 0;
  for (const auto& t : mesh.triangles)
    area += 0.5 * (mesh.positions[t[1]] - mesh.positions[t[0]]).cast<double>().cross((mesh.positions[t[2]] - mesh.positions[t[0]]).cast<double>()).norm();
  // A grid of spacing s puts about 2 A / s^2 points on area A (more on slivers).
  return std::max(spacing, std::sqrt(4.0 * area / kMaxSamples));
}

PartSurface::PartSurface(const TriangleMesh& welded, double spacing_) : query(welded), spacing(effectiveSpacing(welded, spacing_)) {
  samples = sampleSurface(welded, spacing);
  std::set<std::pair<uint32_t, uint32_t>> seen;
  for (const auto& t : welded.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t u = std::min(t[k], t[(k + 1) % 3]), v = std::max(t[k], t[(k + 1) % 3]);
      if (seen.emplace(u, v).second) edges.push_back({welded.positions[u].cast<double>(), welded.positions[v].cast<double>()});
    }
  for (const auto& p : welded.positions) vertices.push_back(p.cast<double>());
}

std::shared_ptr<const PartSurface> makePartSurface(const Model& model, double spacing) {
  return std::make_shared<const PartSurface>(weldedSurface(model), spacing);
}

}  // namespace binsynth
