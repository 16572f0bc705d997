#pragma once
// pick: the pick labels of a dataset (docs/pick.md): the pile's support graph, suction points
// per view and parallel-jaw grasps, written to scene_pick.json. Off by default.
#include "config/yaml_node.h"
#include "core/math.h"

namespace binsynth {

struct SuctionCup {
  double diameterMm = 10;       // the cup's rim
  double maxDeviationMm = 0.5;  // seal 0 where the surface under the rim leaves the tangent plane by this much
  double approachMm = 50;       // the approach along the normal must be free of everything for this long
  int topK = 5;                 // per instance and view
};

struct ParallelGripper {
  double minWidthMm = 2, maxWidthMm = 40;  // jaw opening
  Vec3d fingerMm{5, 10, 30};               // each finger: thickness (along the closing axis), width, length (along the approach)
  Vec3d palmMm{0, 20, 15};                 // the palm above the fingers (x 0: spans the largest opening and both fingers)
  double clearanceMm = 0.5;                // between a finger and its contact point
  double approachConeDeg = 30;             // the approach within this of straight down
  int topK = 5;                            // per instance
};

struct PickConfig {
  bool enabled = false;
  double friction = 0.5;    // Coulomb coefficient: contacts and grasps within atan(friction) of their normal
  double contactMm = 0.5;   // render-mesh surfaces this close touch
  SuctionCup suction;
  ParallelGripper gripper;
};

PickConfig parsePickConfig(const YamlNode& node);

}  // namespace binsynth
