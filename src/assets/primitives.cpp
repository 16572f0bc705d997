#include "assets/primitives.h"

#include <cmath>

namespace binsynth {

TriangleMesh makeBox(const Vec3d& size, const Vec3d& center) {
  TriangleMesh m;
  const Vec3d h = 0.5 * size;
  // Each face: normal axis, sign; corners ordered counter-clockwise seen from outside.
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const uint32_t base = static_cast<uint32_t>(m.positions.size());
      const double du[4] = {-1, 1, 1, -1}, dv[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        Vec3d p;
        p[axis] = sign * h[axis];
        p[u] = du[k] * h[u];
        p[v] = dv[k] * h[v];
        m.positions.push_back((p + center).cast<float>());
        Vec3f n = Vec3f::Zero();
        n[axis] = static_cast<float>(sign);
        m.normals.push_back(n);
      }
      if (sign > 0) {
        m.triangles.push_back({base, base + 1, base + 2});
        m.triangles.push_back({base, base + 2, base + 3});
      } else {
        m.triangles.push_back({base, base + 2, base + 1});
        m.triangles.push_back({base, base + 3, base + 2});
      }
    }
  }
  return m;
}

TriangleMesh makePlane(double sizeX, double sizeY) {
  TriangleMesh m;
  const float hx = static_cast<float>(sizeX / 2), hy = static_cast<float>(sizeY / 2);
  m.positions = {{-hx, -hy, 0}, {hx, -hy, 0}, {hx, hy, 0}, {-hx, hy, 0}};
  m.normals.assign(4, Vec3f(0, 0, 1));
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

void appendMesh(TriangleMesh& dst, const TriangleMesh& src) {
  const uint32_t base = static_cast<uint32_t>(dst.positions.size());
  dst.positions.insert(dst.positions.end(), src.positions.begin(), src.positions.end());
  dst.normals.insert(dst.normals.end(), src.normals.begin(), src.normals.end());
  for (const auto& t : src.triangles) dst.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

TriangleMesh makeBin(const Vec3d& inner, double wall) {
  TriangleMesh m;
  const double ox = inner.x() + 2 * wall, oy = inner.y() + 2 * wall;
  appendMesh(m, makeBox({ox, oy, wall}, {0, 0, -wall / 2}));  // floor
  const double hz = inner.z() / 2;
  appendMesh(m, makeBox({wall, oy, inner.z()}, {-(inner.x() + wall) / 2, 0, hz}));
  appendMesh(m, makeBox({wall, oy, inner.z()}, {(inner.x() + wall) / 2, 0, hz}));
  appendMesh(m, makeBox({inner.x(), wall, inner.z()}, {0, -(inner.y() + wall) / 2, hz}));
  appendMesh(m, makeBox({inner.x(), wall, inner.z()}, {0, (inner.y() + wall) / 2, hz}));
  return m;
}

TriangleMesh makeSphere(double radius, int rings, int segments) {
  TriangleMesh m;
  for (int r = 0; r <= rings; ++r) {
    const double theta = M_PI * r / rings;
    for (int s = 0; s <= segments; ++s) {
      const double phi = 2 * M_PI * s / segments;
      const Vec3d n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      m.positions.push_back((radius * n).cast<float>());
      m.normals.push_back(n.cast<float>());
      m.uvs.emplace_back(float(s) / segments, 1.0f - float(r) / rings);
    }
  }
  const uint32_t row = static_cast<uint32_t>(segments + 1);
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = r * row + s, b = a + row, c = b + 1, d = a + 1;
      if (r > 0) m.triangles.push_back({a, b, d});             // no zero-area triangles at the poles
      if (r < rings - 1) m.triangles.push_back({d, b, c});
    }
  return m;
}

TriangleMesh makeCylinder(double radius, double height, int segments) {
  TriangleMesh m;
  const float hz = static_cast<float>(height / 2);
  auto ring = [&](float z, bool side, const Vec3f& capNormal) {
    const uint32_t first = static_cast<uint32_t>(m.positions.size());
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * M_PI * s / segments;
      const Vec3f radial(static_cast<float>(std::cos(phi)), static_cast<float>(std::sin(phi)), 0.0f);
      m.positions.push_back(Vec3f(static_cast<float>(radius) * radial.x(), static_cast<float>(radius) * radial.y(), z));
      m.normals.push_back(side ? radial : capNormal);
      m.uvs.emplace_back(float(s) / segments, z > 0 ? 1.0f : 0.0f);
    }
    return first;
  };
  const uint32_t n = static_cast<uint32_t>(segments);
  // Side: its own rings so that the side normals stay smooth and the caps flat.
  const uint32_t b = ring(-hz, true, {}), t = ring(hz, true, {});
  for (uint32_t s = 0; s < n; ++s) {
    const uint32_t s1 = (s + 1) % n;
    m.triangles.push_back({b + s, b + s1, t + s1});  // counter-clockwise seen from outside
    m.triangles.push_back({b + s, t + s1, t + s});
  }
  for (const bool top : {false, true}) {
    const Vec3f normal(0, 0, top ? 1.0f : -1.0f);
    const uint32_t r = ring(top ? hz : -hz, false, normal);
    const uint32_t c = static_cast<uint32_t>(m.positions.size());
    m.positions.push_back(Vec3f(0, 0, top ? hz : -hz));
    m.normals.push_back(normal);
    m.uvs.emplace_back(0.5f, 0.5f);
    for (uint32_t s = 0; s < n; ++s) {
      const uint32_t s1 = (s + 1) % n;
      if (top) m.triangles.push_back({c, r + s, r + s1});
      else m.triangles.push_back({c, r + s1, r + s});
    }
  }
  return m;
}

}  // namespace binsynth
