#pragma once
// Interpenetration of a settled pile measured on the posed *render meshes*, independently of
// the collision pieces and of Bullet: what the images and labels will show.
//
// Two parts overlap when their surfaces cross (every edge of one is tested against the other's
// triangles, both ways) or one holds a vertex of the other. Their depth is the shortest push
// that separates the surface samples: for each of 26 directions, the farthest any sample of one
// inside the other must travel to leave it, both ways; the smallest over the directions. A
// thin part poking through a thin wall counts as deep as it pokes, not as thin as the wall. Parts against the bin: the depth of surface samples inside
// the floor and wall boxes (or inside a user bin mesh).
#include <tuple>
#include <vector>

#include "physics/bin_spec.h"
#include "physics/part_surface.h"

namespace binsynth {

struct MeshPenetrationReport {
  double maxPartPart = 0;   // mm, deepest overlap between two parts (0 = none)
  double maxPartBin = 0;    // mm, deepest overlap between a part and the bin (floor, walls)
  double p99PartPart = 0;   // mm, 99th percentile over close pairs (bounding boxes overlap)
  int closePairs = 0;       // part pairs whose bounding boxes overlap
  std::vector<double> partBin;                         // per part, mm
  std::vector<std::tuple<int, int, double>> overlaps;  // pairs (i < j) deeper than `reportAbove`
};

// surfaceOf[i] is the surface of part i, posed by worldFromModel[i]. A user bin mesh is measured
// through `binSurface` (its PartSurface, built here when null).
MeshPenetrationReport measureMeshPenetration(const std::vector<const PartSurface*>& surfaceOf, const std::vector<Rigid3d>& worldFromModel,
                                             const BinSpec& bin, double reportAbove = 0.5, const PartSurface* binSurface = nullptr);

// Depth of B's surface in A and A's in B (max of both), for B posed by aFromB in A's frame.
double meshPairPenetration(const PartSurface& a, const PartSurface& b, const Rigid3d& aFromB);

}  // namespace binsynth
