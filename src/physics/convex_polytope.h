#pragma once
// A convex hull as a polytope: vertices, faces (vertex index loops, counter-clockwise seen from
// outside) and face planes. What the coverage check and the decomposition's excess test need.
#include <vector>

#include "core/math.h"

namespace binsynth {

// One convex collision piece: its hull vertices (model frame, mm) and volume.
struct ConvexPiece {
  std::vector<Vec3d> points;
  double volume = 0;  // mm^3
};

struct ConvexPolytope {
  std::vector<Vec3d> vertices;
  std::vector<std::vector<int>> faces;
  std::vector<Vec3d> normals;   // unit, outward, one per face
  std::vector<double> offsets;  // plane: normal . x = offset
  Aabb3d bounds;

  // Largest signed distance to a face plane: <= 0 inside; outside, a lower bound of the
  // Euclidean distance (equal to it where the nearest feature is a face).
  double planeDistance(const Vec3d& p) const;
  // Euclidean distance from p to the polytope (0 inside).
  double distance(const Vec3d& p) const;
};

// Throws std::runtime_error when the points span no volume.
ConvexPolytope convexPolytope(const std::vector<Vec3d>& points);

// Points on the polytope's faces at most `spacing` apart (vertices included).
std::vector<Vec3d> samplePolytopeFaces(const ConvexPolytope& poly, double spacing);

}  // namespace binsynth
