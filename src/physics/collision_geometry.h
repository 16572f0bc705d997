#pragma once
// Collision geometry of a part, from the same mesh the renderer uses: one convex hull, or a
// convex decomposition (Bullet extras' HACD) for non-convex parts. Decompositions are cached
// on disk keyed by mesh content and parameters, so each is computed once.
#include <filesystem>
#include <string>
#include <vector>

#include "assets/triangle_mesh.h"

namespace binsynth {

struct ConvexPiece {
  std::vector<Vec3d> points;  // hull vertices, model frame, mm
  double volume = 0;          // mm^3
};

struct CollisionGeometry {
  std::vector<ConvexPiece> pieces;
  std::string method;         // "hull" or "decomposition"
  double meshVolume = 0;      // of the closed render mesh, mm^3
  double hullVolume = 0;      // of its single convex hull
  bool fromCache = false;
};

enum class CollisionMethod { Auto, Hull, Decompose };

struct DecompositionParams {
  double concavity = 0.4;       // HACD concavity limit in mm (smaller = more pieces)
  int maxPieces = 16;
  int maxVerticesPerHull = 48;  // fewer points = faster contacts
  double autoConvexity = 0.92;  // Auto: decompose when mesh volume / hull volume is below this
};

// Welds vertices at identical positions (files often split them at sharp edges).
TriangleMesh weldVertices(const TriangleMesh& mesh);

// Signed volume of a closed mesh (mm^3); negative when the triangles face inwards.
double meshVolume(const TriangleMesh& mesh);

// Volume, centre of mass and second moment (integral of x x^T dV) of the convex hull of points,
// uniform unit density, mm.
struct HullMass {
  double volume = 0;
  Vec3d centroid = Vec3d::Zero();
  Mat3d secondMoment = Mat3d::Zero();
};
HullMass hullMassProperties(const std::vector<Vec3d>& points);

// Convex hull of points: its vertices and volume. Throws std::runtime_error on degenerate input.
ConvexPiece convexHullOf(const std::vector<Vec3d>& points);

// cacheDir empty = no cache.
CollisionGeometry buildCollisionGeometry(const Model& model, CollisionMethod method, const DecompositionParams& params,
                                         const std::filesystem::path& cacheDir);

// Collision pieces from a user-supplied collision mesh: one convex hull per connected component.
CollisionGeometry collisionFromComponents(const Model& collisionModel);

}  // namespace binsynth
