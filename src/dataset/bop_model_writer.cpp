#include "dataset/bop_model_writer.h"

#include <fmt/format.h>

#include <sstream>

#include "physics/collision_geometry.h"

namespace binsynth {

std::string bopPlyText(const Model& model) {
  size_t nv = 0, nf = 0;
  for (const auto& p : model.parts) nv += p.mesh.positions.size(), nf += p.mesh.triangles.size();
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\ncomment written by binsynth, units mm\nelement vertex " << nv
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\nelement face " << nf
      << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : model.parts)
    for (size_t i = 0; i < p.mesh.positions.size(); ++i) {
      const Vec3f& v = p.mesh.positions[i];
      const Vec3f& n = p.mesh.normals[i];
      out << fmt::format("{:.9g} {:.9g} {:.9g} {:.7g} {:.7g} {:.7g}\n", v.x(), v.y(), v.z(), n.x(), n.y(), n.z());
    }
  size_t base = 0;
  for (const auto& p : model.parts) {
    for (const auto& t : p.mesh.triangles) out << "3 " << t[0] + base << " " << t[1] + base << " " << t[2] + base << "\n";
    base += p.mesh.positions.size();
  }
  return out.str();
}

nlohmann::json modelInfo(const Model& model) {
  std::vector<Vec3d> pts;
  for (const auto& p : model.parts)
    for (const auto& v : p.mesh.positions) pts.push_back(v.cast<double>());
  const Aabb3d b = model.bounds();
  // The diameter is attained between hull vertices: search those only.
  std::vector<Vec3d> hull;
  try {
    hull = convexHullOf(pts).points;
  } catch (const std::exception&) {
    hull = pts;
  }
  double d2 = 0;
  for (size_t i = 0; i < hull.size(); ++i)
    for (size_t j = i + 1; j < hull.size(); ++j) d2 = std::max(d2, (hull[i] - hull[j]).squaredNorm());
  return {{"diameter", std::sqrt(d2)}, {"min_x", b.lo.x()}, {"min_y", b.lo.y()}, {"min_z", b.lo.z()},
          {"size_x", b.size().x()}, {"size_y", b.size().y()}, {"size_z", b.size().z()}};
}

}  // namespace binsynth
