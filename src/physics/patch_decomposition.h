#pragma once
// Collision pieces that enclose the render mesh by construction: the surface is cut into
// patches and each piece is the convex hull of one patch's vertices plus the same vertices
// moved inwards (a slab under the patch). Every triangle lies in its own patch's hull, so the
// union of the pieces contains the whole surface exactly. A patch is split (by normal, then in
// space) until its hull stays within `maxExcess` of the mesh: hulls of concave patches would
// otherwise fill cavities, holes and notches with collision geometry that the render mesh does
// not have. See docs/physics.md for the measurements behind the defaults.
#include <functional>
#include <vector>

#include "assets/triangle_mesh.h"
#include "physics/convex_polytope.h"
#include "physics/mesh_query.h"

namespace binsynth {

struct PatchParams {
  double maxExcess = 0.3;        // mm a piece may stand outside the render mesh (a gap, never an overlap)
  double maxDepth = 3.0;         // mm a slab reaches under its patch (less where the part is thinner)
  double maxNormalAngleDeg = 60; // a patch's triangles face within this of its mean normal
  int maxHullVertices = 64;      // patches with larger hulls are split (contact cost grows with it)
};

struct PatchStats {
  int splits = 0;
  int patches = 0;         // pieces before merging
  int merges = 0;
  double worstExcess = 0;  // mm, largest excess of an accepted piece
};

// `progress(trianglesDone, trianglesTotal, pieces)` is called now and then.
std::vector<ConvexPiece> patchDecomposition(const TriangleMesh& welded, const MeshQuery& query, const PatchParams& params,
                                            PatchStats* stats = nullptr,
                                            const std::function<void(size_t, size_t, size_t)>& progress = {});

}  // namespace binsynth
