#pragma once
// The static bin as five boxes (floor and four walls), mm, floor top at z = 0.
#include <vector>

#include "physics/bin_spec.h"

namespace binsynth {

struct BoxPiece {
  Vec3d center;
  Vec3d halfExtents;
};

std::vector<BoxPiece> binBoxes(const BinSpec& bin);

}  // namespace binsynth
