#pragma once
// Geometric queries on one triangle surface (a part's render mesh in its model frame, or a bin
// mesh), on an Embree BVH: inside tests (ray parity), unsigned distance to the surface
// (closest point), and segment crossings. Independent of the collision pieces and of Bullet:
// this is what measures the render meshes. Thread-safe after construction.
#include <memory>
#include <vector>

#include "assets/triangle_mesh.h"
#include "core/math.h"

namespace binsynth {

class MeshQuery {
 public:
  explicit MeshQuery(const TriangleMesh& mesh);
  ~MeshQuery();
  MeshQuery(const MeshQuery&) = delete;
  MeshQuery& operator=(const MeshQuery&) = delete;

  // Inside the closed surface: the majority of three rays in fixed directions crosses it an odd
  // number of times (a crack in a real CAD mesh flips at most one of them).
  bool inside(const Vec3d& p) const;
  // Distance to the nearest surface point; `limit` when none is nearer than it.
  double distance(const Vec3d& p, double limit = std::numeric_limits<double>::infinity()) const;
  // Every point where the segment a-b crosses the surface, appended to `out`.
  void segmentCrossings(const Vec3d& a, const Vec3d& b, std::vector<Vec3d>& out) const;
  // First surface hit along the ray o + t d (|d| = 1) for t in (tMin, tMax); tMax when none.
  double firstHit(const Vec3d& o, const Vec3d& d, double tMin, double tMax) const;
  // The same, with the triangle hit (-1: none).
  double firstHit(const Vec3d& o, const Vec3d& d, double tMin, double tMax, int* tri) const;
  // The triangle nearest to p within `limit` (-1: none) and its distance.
  int closestTriangle(const Vec3d& p, double limit, double& dist) const;
  // A triangle's unit normal by its winding (outward on a closed, consistently wound surface).
  Vec3d triangleNormal(int tri) const;

  const Aabb3d& bounds() const { return bounds_; }
  const TriangleMesh& mesh() const { return mesh_; }

 private:
  int crossings(const Vec3d& p, const Vec3d& dir) const;
  struct Embree;
  std::unique_ptr<Embree> embree_;
  TriangleMesh mesh_;  // positions and triangles only
  Aabb3d bounds_;
};

// Closest point to p on the triangle a b c (Ericson, Real-Time Collision Detection 5.1.5).
Vec3d closestPointOnTriangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c);

}  // namespace binsynth
