#pragma once
// Does a set of collision pieces enclose the render surface? Every surface sample is tested
// against the pieces; a sample farther than `tolerance` outside all of them is "outside".
// Runs whenever pieces are built, loaded from the cache or given as a collision mesh.
#include <vector>

#include "physics/convex_polytope.h"

namespace binsynth {

struct Coverage {
  size_t samples = 0;
  size_t outside = 0;   // samples farther than the tolerance from every piece
  double worst = 0;     // mm, largest distance of a sample from the union of the pieces
  double tolerance = 0;
  double outsideShare() const { return samples ? double(outside) / double(samples) : 0.0; }
  bool ok() const { return outside == 0; }
};

Coverage measureCoverage(const std::vector<ConvexPiece>& pieces, const std::vector<Vec3d>& samples, double tolerance);

}  // namespace binsynth
