#pragma once
// The static bin parts are dropped into: five boxes (floor and walls) or a user mesh, mm.
#include <memory>

#include "assets/triangle_mesh.h"
#include "core/math.h"

namespace binsynth {

struct BinSpec {
  Vec3d innerSize{300, 200, 100};  // mm; floor top at z = 0, centred on the origin
  double wall = 8;                 // mm
  // Funnel walls: each wall leans outwards by this many degrees from vertical, so that the rim's
  // opening is innerSize's x and y and the floor is 2 z tan(slope) smaller each way (0: upright).
  double wallSlopeDeg = 0;
  // Optional user bin (a static triangle mesh, mm, floor top at z = 0). innerSize still gives
  // the spawn area and the "inside the bin" test.
  std::shared_ptr<const Model> mesh;
  double friction = 0.6;
  double restitution = 0.05;
};

}  // namespace binsynth
