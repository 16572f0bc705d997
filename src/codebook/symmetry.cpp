#include "codebook/symmetry.h"

#include <algorithm>
#include <cmath>

#include "core/rng.h"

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

static constexpr double kPi = 3.14159265358979323846, kDeg = 180 / kPi;

std::vector<size_t> reduceByContinuousSymmetry(const std::vector<Mat3d>& rotations, const Vec3d& axis, bool flip, double slackDeg) {
  const Vec3d a = axis.normalized();
  std::vector<size_t> kept;
  for (size_t i = 0; i < rotations.size(); ++i) {
    const Vec3d d = rotations[i] * a;
    if (flip && d.z() < -std::sin(slackDeg / kDeg)) continue;
    Eigen::Quaterniond c = Eigen::Quaterniond::FromTwoVectors(a, d);  // canonical: shortest arc
    const Mat3d twist = c.toRotationMatrix().transpose() * rotations[i];  // fixes a: a rotation about it
    const double phi = std::acos(std::clamp((twist.trace() - 1) * 0.5, -1.0, 1.0)) * kDeg;
    if (phi <= slackDeg) kept.push_back(i);
  }
  return kept;
}

static double classAngleDeg(const Mat3d& m, const Vec3d& a) {
  // trace(M Rot_a(t)) = A + B cos t + C sin t; its maximum over t is A + sqrt(B^2 + C^2).
  Mat3d ax;
  ax << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  const double A = a.dot(m * a), B = m.trace() - A, C = (m * ax).trace();
  const double tr = A + std::sqrt(B * B + C * C);
  return std::acos(std::clamp((tr - 1) * 0.5, -1.0, 1.0)) * kDeg;
}

double continuousClassDistanceDeg(const Mat3d& a, const Mat3d& b, const Vec3d& axis, const Mat3d* flip) {
  const Vec3d n = axis.normalized();
  double best = classAngleDeg(a.transpose() * b, n);
  if (flip) best = std::min(best, classAngleDeg(a.transpose() * b * *flip, n));
  return best;
}

double measureContinuousCoveringDeg(const std::vector<Mat3d>& rotations, const Vec3d& axis, const Mat3d* flip, int probes, uint64_t seed) {
  Rng rng(deriveSeed(seed, 0, "continuous-covering-probes"));
  double worst = 0;
  for (int p = 0; p < probes; ++p) {
    const double u1 = rng.uniform(), u2 = 2 * kPi * rng.uniform(), u3 = 2 * kPi * rng.uniform();
    const Eigen::Quaterniond q(std::sqrt(u1) * std::cos(u3), std::sqrt(1 - u1) * std::sin(u2), std::sqrt(1 - u1) * std::cos(u2), std::sqrt(u1) * std::sin(u3));
    const Mat3d r = q.normalized().toRotationMatrix();
    double best = 1e9;
    for (const Mat3d& k : rotations) best = std::min(best, continuousClassDistanceDeg(k, r, axis, flip));
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace binsynth
