#pragma once
// Linear-algebra vocabulary. Transforms are named by their frames: `camFromModel` maps model
// coordinates into camera coordinates (p_cam = camFromModel * p_model). All lengths are mm.
#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace binsynth {

using Vec2f = Eigen::Vector2f;
using Vec3f = Eigen::Vector3f;
using Vec2d = Eigen::Vector2d;
using Vec3d = Eigen::Vector3d;
using Vec4d = Eigen::Vector4d;
using Mat3d = Eigen::Matrix3d;
using Mat4d = Eigen::Matrix4d;
using Rigid3d = Eigen::Isometry3d;

// An axis-aligned box; empty when lo > hi.
struct Aabb3d {
  Vec3d lo = Vec3d::Constant(std::numeric_limits<double>::infinity());
  Vec3d hi = Vec3d::Constant(-std::numeric_limits<double>::infinity());
  void extend(const Vec3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  bool empty() const { return (lo.array() > hi.array()).any(); }
  Vec3d size() const { return hi - lo; }
  Vec3d center() const { return 0.5 * (lo + hi); }
  Vec3d corner(int i) const { return {(i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z()}; }
};

// Rotation angle (degrees) of R1^T R2.
inline double rotationAngleDeg(const Mat3d& r1, const Mat3d& r2) {
  const double c = std::clamp(((r1.transpose() * r2).trace() - 1.0) * 0.5, -1.0, 1.0);
  return std::acos(c) * 180.0 / 3.14159265358979323846;
}

}  // namespace binsynth
