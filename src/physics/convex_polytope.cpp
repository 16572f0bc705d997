#include "physics/convex_polytope.h"

#include <LinearMath/btConvexHullComputer.h>

#include <stdexcept>

#include "physics/mesh_query.h"

namespace binsynth {

ConvexPolytope convexPolytope(const std::vector<Vec3d>& points) {
  if (points.size() < 4) throw std::runtime_error("a convex hull needs at least 4 points");
  btConvexHullComputer hc;
  hc.compute(points.data()->data(), sizeof(Vec3d), static_cast<int>(points.size()), 0, 0);
  if (hc.vertices.size() < 4 || hc.faces.size() < 4) throw std::runtime_error("the points are flat: no convex volume");
  ConvexPolytope p;
  for (int i = 0; i < hc.vertices.size(); ++i) {
    p.vertices.emplace_back(hc.vertices[i].x(), hc.vertices[i].y(), hc.vertices[i].z());
    p.bounds.extend(p.vertices.back());
  }
  for (int f = 0; f < hc.faces.size(); ++f) {
    std::vector<int> loop;
    const btConvexHullComputer::Edge* first = &hc.edges[hc.faces[f]];
    const btConvexHullComputer::Edge* e = first;
    do {
      loop.push_back(e->getSourceVertex());
      e = e->getNextEdgeOfFace();
    } while (e != first);
    // Newell's normal of the loop: robust for nearly collinear vertices.
    Vec3d n = Vec3d::Zero(), c = Vec3d::Zero();
    for (size_t i = 0; i < loop.size(); ++i) {
      const Vec3d& a = p.vertices[loop[i]];
      const Vec3d& b = p.vertices[loop[(i + 1) % loop.size()]];
      n += a.cross(b);
      c += a;
    }
    c /= double(loop.size());
    if (!(n.norm() > 0)) continue;
    n.normalize();
    // Orientation: the outward normal points away from the vertex centroid.
    Vec3d centroid = Vec3d::Zero();
    for (const auto& v : p.vertices) centroid += v;
    centroid /= double(p.vertices.size());
    if (n.dot(c - centroid) < 0) {
      n = -n;
      std::reverse(loop.begin(), loop.end());
    }
    double off = -std::numeric_limits<double>::infinity();
    for (int v : loop) off = std::max(off, n.dot(p.vertices[v]));
    p.faces.push_back(std::move(loop));
    p.normals.push_back(n);
    p.offsets.push_back(off);
  }
  return p;
}

double ConvexPolytope::planeDistance(const Vec3d& x) const {
  double d = -std::numeric_limits<double>::infinity();
  for (size_t f = 0; f < normals.size(); ++f) d = std::max(d, normals[f].dot(x) - offsets[f]);
  return d;
}

double ConvexPolytope::distance(const Vec3d& x) const {
  if (planeDistance(x) <= 0) return 0;
  // Outside: the nearest point lies on a face whose plane the point is in front of.
  double best = std::numeric_limits<double>::infinity();
  for (size_t f = 0; f < faces.size(); ++f) {
    if (normals[f].dot(x) - offsets[f] <= 0) continue;
    const auto& loop = faces[f];
    for (size_t i = 1; i + 1 < loop.size(); ++i)
      best = std::min(best, (closestPointOnTriangle(x, vertices[loop[0]], vertices[loop[i]], vertices[loop[i + 1]]) - x).norm());
  }
  return best;
}

std::vector<Vec3d> samplePolytopeFaces(const ConvexPolytope& poly, double spacing) {
  std::vector<Vec3d> out = poly.vertices;
  for (const auto& loop : poly.faces)
    for (size_t i = 1; i + 1 < loop.size(); ++i) {
      const Vec3d &a = poly.vertices[loop[0]], &b = poly.vertices[loop[i]], &c = poly.vertices[loop[i + 1]];
      const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
      const int n = std::max(1, static_cast<int>(std::ceil(longest / spacing)));
      for (int u = 0; u <= n; ++u)
        for (int v = 0; u + v <= n; ++v) out.push_back(a + (b - a) * (double(u) / n) + (c - a) * (double(v) / n));
    }
  return out;
}

}  // namespace binsynth
