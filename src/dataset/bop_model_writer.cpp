#include "dataset/bop_model_writer.h"

#include "core/hash.h"

#include <fmt/format.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <cmath>
#include <tuple>
#include <sstream>
#include <filesystem>
#include <algorithm>

#include "physics/collision_geometry.h"

namespace binsynth {

std::string bopPlyText(const Model& model) { return bopPly(model, FileAppearance::Ignore, 0).text; }

BopPly bopPly(const Model& model, FileAppearance appearance, int objId) {
  BopPly out;
  size_t nv = 0, nf = 0;
  bool colours = false;
  for (const auto& p : model.parts) nv += p.mesh.positions.size(), nf += p.mesh.triangles.size(), colours = colours || !p.mesh.colors.empty();
  // The base-colour texture of the textured parts, if they share one and have UVs.
  std::string texture;
  for (const auto& p : model.parts) {
    const bool slot = p.materialSlot >= 0 && p.materialSlot < static_cast<int>(model.materials.size());
    const std::string t = slot ? model.materials[p.materialSlot].baseColorTexture : "";
    if (t.empty() || p.mesh.uvs.size() != p.mesh.positions.size()) continue;
    if (texture.empty()) texture = t;
    else if (t != texture) out.warning = "parts with different textures: models/ keeps " + texture + " only";
  }
  if (appearance == FileAppearance::Ignore) colours = false, texture.clear(), out.warning.clear();
  if (!texture.empty()) {
    out.textureSource = texture;
    out.textureName = fmt::format("obj_{:06d}{}", objId, std::filesystem::path(texture).extension().string());
  }
  std::ostringstream o;
  o << "ply\nformat ascii 1.0\ncomment written by binsynth, units mm\n";
  if (!texture.empty()) o << "comment TextureFile " << out.textureName << "\n";
  o << "element vertex " << nv << "\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\n";
  if (colours) o << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (!texture.empty()) o << "property float texture_u\nproperty float texture_v\n";
  o << "element face " << nf << "\nproperty list uchar int vertex_indices\nend_header\n";
  auto byte = [](float c) { return static_cast<int>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f)); };
  for (const auto& p : model.parts) {
    const bool slot = p.materialSlot >= 0 && p.materialSlot < static_cast<int>(model.materials.size());
    const bool own = slot && model.materials[p.materialSlot].baseColorTexture == texture && p.mesh.uvs.size() == p.mesh.positions.size();
    for (size_t i = 0; i < p.mesh.positions.size(); ++i) {
      const Vec3f& v = p.mesh.positions[i];
      const Vec3f& n = p.mesh.normals[i];
      o << fmt::format("{:.9g} {:.9g} {:.9g} {:.7g} {:.7g} {:.7g}", v.x(), v.y(), v.z(), n.x(), n.y(), n.z());
      if (colours) {
        const Vec3f c = p.mesh.colors.empty() ? Vec3f::Ones() : p.mesh.colors[i];
        o << fmt::format(" {} {} {}", byte(c.x()), byte(c.y()), byte(c.z()));
      }
      if (!texture.empty()) {
        const Vec2f uv = own ? p.mesh.uvs[i] : Vec2f(0, 0);
        o << fmt::format(" {:.9g} {:.9g}", uv.x(), uv.y());
      }
      o << "\n";
    }
  }
  size_t base = 0;
  for (const auto& p : model.parts) {
    for (const auto& t : p.mesh.triangles) o << "3 " << t[0] + base << " " << t[1] + base << " " << t[2] + base << "\n";
    base += p.mesh.positions.size();
  }
  out.text = o.str();
  return out;
}

namespace {

double farthestFrom(const std::vector<Vec3d>& pts, const Vec3d& p, size_t& at) {
  double best = -1;
  for (size_t i = 0; i < pts.size(); ++i) {
    const double d2 = (pts[i] - p).squaredNorm();
    if (d2 > best) best = d2, at = i;
  }
  return best;
}

}  // namespace

// Exact (all pairs) for up to kExactDiameterPoints hull vertices. Above, the largest width over
// the directions through the cell centres of a 32 x 32 grid on three faces of the cube (width is
// the same along u and -u): every unit vector lies within asin(sqrt(2)/32) of one of them, so the
// largest width W satisfies W <= D <= W / cos(asin(sqrt(2)/32)) = 1.00098 W. The pair that
// gives W is then improved by farthest-point steps (each end replaced by the vertex farthest from
// the other) until no step lengthens it. The result is a distance between two vertices, at most
// 0.098 % below the true diameter; O(3072 n) instead of O(n^2).
double vertexDiameter(const std::vector<Vec3d>& pts) {
  const size_t n = pts.size();
  double d2 = 0;
  if (n <= kExactDiameterPoints) {
    for (size_t i = 0; i < n; ++i)
      for (size_t j = i + 1; j < n; ++j) d2 = std::max(d2, (pts[i] - pts[j]).squaredNorm());
    return std::sqrt(d2);
  }
  constexpr int kGrid = 32;
  std::vector<Vec3d> dirs;
  for (int face = 0; face < 3; ++face)
    for (int a = 0; a < kGrid; ++a)
      for (int b = 0; b < kGrid; ++b) {
        const double u = -1 + (2 * a + 1.0) / kGrid, v = -1 + (2 * b + 1.0) / kGrid;
        Vec3d d = face == 0 ? Vec3d(1, u, v) : face == 1 ? Vec3d(u, 1, v) : Vec3d(u, v, 1);
        dirs.push_back(d.normalized());
      }
  struct Best {
    double width = -1;
    size_t lo = 0, hi = 0;
  };
  const Best best = tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, dirs.size()), Best{},
      [&](const tbb::blocked_range<size_t>& r, Best b) {
        for (size_t k = r.begin(); k != r.end(); ++k) {
          double mn = 1e300, mx = -1e300;
          size_t imn = 0, imx = 0;
          for (size_t i = 0; i < n; ++i) {
            const double x = pts[i].dot(dirs[k]);
            if (x < mn) mn = x, imn = i;
            if (x > mx) mx = x, imx = i;
          }
          if (mx - mn > b.width) b = {mx - mn, imn, imx};
        }
        return b;
      },
      [](const Best& a, const Best& b) {  // a total order: the same pair whatever the split
        return std::tie(b.width, a.lo, a.hi) > std::tie(a.width, b.lo, b.hi) ? b : a;
      });
  size_t p = best.lo, q = best.hi;
  d2 = (pts[p] - pts[q]).squaredNorm();
  for (int step = 0; step < 100; ++step) {
    size_t q2 = q, p2 = p;
    const double a = farthestFrom(pts, pts[p], q2);
    const double b = farthestFrom(pts, pts[q2], p2);
    if (std::max(a, b) <= d2) break;
    d2 = std::max(a, b);
    p = p2, q = q2;
  }
  return std::sqrt(d2);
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
  return {{"diameter", vertexDiameter(hull)}, {"min_x", b.lo.x()}, {"min_y", b.lo.y()}, {"min_z", b.lo.z()},
          {"size_x", b.size().x()}, {"size_y", b.size().y()}, {"size_z", b.size().z()}};
}

uint64_t modelContentHash(const Model& m) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (const auto& p : m.parts) {
    h = fnv1a64(p.mesh.positions.data(), p.mesh.positions.size() * sizeof(Vec3f), h);
    h = fnv1a64(p.mesh.triangles.data(), p.mesh.triangles.size() * sizeof(p.mesh.triangles[0]), h);
  }
  return h;
}

}  // namespace binsynth
