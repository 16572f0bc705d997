#include "codebook/symmetry.h"

#include <cmath>

namespace binsynth {

std::vector<Mat3d> symmetryGroup(const SymmetrySpec& spec) {
  std::vector<Mat3d> gens;
  for (const Mat4d& m : spec.discrete) gens.push_back(m.topLeftCorner<3, 3>());
  for (const ContinuousSymmetry& c : spec.continuous)
    gens.push_back(Eigen::AngleAxisd(2 * 3.14159265358979323846 / spec.continuousSteps, c.axis.normalized()).toRotationMatrix());
  std::vector<Mat3d> group = {Mat3d::Identity()};
  auto contains = [&](const Mat3d& r) {
    for (const Mat3d& g : group)
      if ((g - r).cwiseAbs().maxCoeff() < 1e-6) return true;
    return false;
  };
  // Closure under multiplication by the generators (bounded: a finite rotation group of
  // practical objects has at most a few hundred elements).
  for (size_t i = 0; i < group.size() && group.size() < 4096; ++i)
    for (const Mat3d& g : gens) {
      const Mat3d r = group[i] * g;
      if (!contains(r)) group.push_back(r);
    }
  return group;
}

std::vector<size_t> reduceBySymmetry(const std::vector<Mat3d>& rotations, const std::vector<Mat3d>& group, double slackDeg) {
  auto angle = [](const Mat3d& r) { return std::acos(std::clamp((r.trace() - 1) * 0.5, -1.0, 1.0)) * 180 / 3.14159265358979323846; };
  std::vector<size_t> kept;
  for (size_t i = 0; i < rotations.size(); ++i) {
    const double own = angle(rotations[i]);
    bool keep = true;
    for (size_t g = 1; g < group.size() && keep; ++g) keep = own <= angle(rotations[i] * group[g]) + slackDeg;
    if (keep) kept.push_back(i);
  }
  return kept;
}

}  // namespace binsynth
