#pragma once
// The static bin as five boxes (floor and four walls), mm, floor top at z = 0. Funnel walls are
// boxes turned about their length (their inner faces meet along the bin's inner edges; outside,
// at the bottom corners, the boxes run past each other).
#include <vector>

#include "physics/bin_spec.h"

namespace binsynth {

struct BoxPiece {
  Vec3d center;
  Vec3d halfExtents;                    // along the box's own axes
  Mat3d rotation = Mat3d::Identity();   // world from box axes (about the centre)
};

std::vector<BoxPiece> binBoxes(const BinSpec& bin);
// Those boxes as one triangle mesh (mm, world frame): the render mesh of a funnel bin.
TriangleMesh binBoxesMesh(const BinSpec& bin);

}  // namespace binsynth
