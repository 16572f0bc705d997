#pragma once
// An object's symmetries in BOP's form (models_info.json): discrete ones as rigid 4x4 transforms
// in the model frame (mm, identity implicit), continuous ones as an axis through an offset
// point (rotation by any angle about it maps the model onto itself).
#include <vector>

#include "core/math.h"

namespace binsynth {

struct ContinuousSymmetry {
  Vec3d axis{0, 0, 1};
  Vec3d offset{0, 0, 0};
};

struct SymmetrySpec {
  std::vector<Mat4d> discrete;
  std::vector<ContinuousSymmetry> continuous;
  int continuousSteps = 72;  // codebooks sample a continuous symmetry as this cyclic group
  bool empty() const { return discrete.empty() && continuous.empty(); }
};

}  // namespace binsynth
