#pragma once
// Collision geometry of a part, from the same mesh the renderer uses, always enclosing it: one
// convex hull for (nearly) convex parts, surface-patch pieces (patch_decomposition.h) for the
// others, or a user collision mesh. Whatever the source, the coverage check (coverage.h)
// proves the pieces hold the render surface before a drop may use them. Decompositions are
// cached on disk keyed by mesh content and parameters, and re-checked when loaded.
#include <filesystem>
#include <string>
#include <vector>

#include "assets/triangle_mesh.h"
#include "physics/convex_polytope.h"
#include "physics/coverage.h"
#include "physics/patch_decomposition.h"

namespace binsynth {

struct PartSurface;

// Volume, centre of mass and second moment (integral of x x^T dV) of a solid, uniform unit
// density, mm.
struct HullMass {
  double volume = 0;
  Vec3d centroid = Vec3d::Zero();
  Mat3d secondMoment = Mat3d::Zero();
};

struct CollisionGeometry {
  std::vector<ConvexPiece> pieces;
  std::string method;         // "hull", "patches" or "collision_mesh"
  double meshVolume = 0;      // of the closed render mesh, mm^3
  double hullVolume = 0;      // of its single convex hull
  HullMass mass;              // of the closed render mesh (the body's mass and inertia)
  Coverage coverage;          // of the render surface by the pieces
  bool fromCache = false;
  double seconds = 0;         // to build (or load and check)
};

enum class CollisionMethod { Auto, Hull, Decompose };

struct DecompositionParams {
  PatchParams patches;
  int maxVerticesPerHull = 48;    // hull method: first try with this many points, more if coverage needs them
  double autoConvexity = 0.92;    // Auto: decompose when mesh volume / hull volume is below this
  double coverageTolerance = 0.2; // mm a render-surface point may lie outside every piece
};

// Welds vertices at identical positions (files often split them at sharp edges).
TriangleMesh weldVertices(const TriangleMesh& mesh);

// Signed volume of a closed mesh (mm^3); negative when the triangles face inwards.
double meshVolume(const TriangleMesh& mesh);
// Mass properties of the solid a closed, outward-facing mesh bounds.
HullMass meshMassProperties(const TriangleMesh& mesh);
HullMass hullMassProperties(const std::vector<Vec3d>& points);

// Convex hull of points: its vertices and volume. Throws std::runtime_error on degenerate input.
ConvexPiece convexHullOf(const std::vector<Vec3d>& points);

// `surface` is makePartSurface(model). cacheDir empty = no cache. Throws InputError when the
// mesh is not closed or no enclosing pieces can be made.
CollisionGeometry buildCollisionGeometry(const Model& model, const PartSurface& surface, CollisionMethod method,
                                         const DecompositionParams& params, const std::filesystem::path& cacheDir);

// Pieces from a user-supplied collision mesh: one convex hull per connected component. Throws
// InputError when they do not enclose the render surface within the tolerance.
CollisionGeometry collisionFromComponents(const Model& collisionModel, const Model& renderModel, const PartSurface& surface,
                                          double tolerance);

}  // namespace binsynth
