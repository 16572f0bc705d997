#pragma once
// Interpenetration measured from poses alone, independently of Bullet's solver state: signed
// distances (GJK, then EPA for overlaps) between every pair of convex pieces with margin 0.
#include <tuple>
#include <vector>

#include "physics/bin_drop.h"

namespace binsynth {

struct PenetrationReport {
  double maxPartPart = 0;  // mm, deepest overlap between two parts (0 = none)
  double maxPartBin = 0;   // mm, deepest overlap between a part and the bin (floor, walls)
  int worstPartA = -1, worstPartB = -1;  // indices into worldFromModel of the deepest part-part overlap
  int worstBinPart = -1, worstBinBox = -1; // and of the deepest part-bin overlap (box 0 = floor, 1-4 = walls)
  int pairsTested = 0;
  std::vector<double> partBin;                        // per part: deepest overlap with the bin, mm
  std::vector<std::tuple<int, int, double>> overlaps; // part pairs (i < j) overlapping by more than `reportAbove`
};

PenetrationReport measurePenetration(const CollisionGeometry& geometry, const std::vector<Rigid3d>& worldFromModel, const BinSpec& bin,
                                     double reportAbove = 0.5);
// Bodies of different shapes: geometryOf[i] is body i's collision geometry.
PenetrationReport measurePenetration(const std::vector<const CollisionGeometry*>& geometryOf, const std::vector<Rigid3d>& worldFromModel,
                                     const BinSpec& bin, double reportAbove = 0.5);

}  // namespace binsynth
