#pragma once
// Uniform sampling of the solid angle a rectangle subtends at a point (Urena, Fajardo and King
// 2013, "An Area-Preserving Parametrization for Spherical Rectangles"): every sample has pdf
// 1 / solidAngle, so a rect light's direct light carries no 1/r^2 or cosine noise from where
// on the rect the sample fell. Below kMinSolidAngle (a far, small light) the construction loses
// precision and area sampling, then nearly as good, is used: `solidAngle` stays 0 to say so.
#include <algorithm>
#include <cmath>

#include "core/math.h"

namespace binsynth {

class SphericalRect {
 public:
  static constexpr double kMinSolidAngle = 1e-7;  // sr

  // Rectangle corner + [0, 1]^2 x (ex, ey), seen from o; ex and ey orthogonal.
  SphericalRect(const Vec3d& o, const Vec3d& corner, const Vec3d& ex, const Vec3d& ey) : o_(o) {
    exLen_ = ex.norm(), eyLen_ = ey.norm();
    x_ = ex / exLen_, y_ = ey / eyLen_, z_ = x_.cross(y_);
    const Vec3d d = corner - o;
    x0_ = d.dot(x_), y0_ = d.dot(y_), z0_ = d.dot(z_);
    if (z0_ > 0) z0_ = -z0_, z_ = -z_;
    x1_ = x0_ + exLen_, y1_ = y0_ + eyLen_;
    if (!(z0_ < 0)) return;  // o in the rect's plane: nothing subtended
    const Vec3d v00(x0_, y0_, z0_), v01(x0_, y1_, z0_), v10(x1_, y0_, z0_), v11(x1_, y1_, z0_);
    const Vec3d n0 = v00.cross(v10).normalized(), n1 = v10.cross(v11).normalized();
    const Vec3d n2 = v11.cross(v01).normalized(), n3 = v01.cross(v00).normalized();
    const double g0 = std::acos(std::clamp(-n0.dot(n1), -1.0, 1.0)), g1 = std::acos(std::clamp(-n1.dot(n2), -1.0, 1.0));
    const double g2 = std::acos(std::clamp(-n2.dot(n3), -1.0, 1.0)), g3 = std::acos(std::clamp(-n3.dot(n0), -1.0, 1.0));
    b0_ = n0.z(), b1_ = n2.z();
    k_ = 2 * 3.14159265358979323846 - g2 - g3;
    const double s = g0 + g1 - k_;
    solidAngle_ = s >= kMinSolidAngle && std::isfinite(s) ? s : 0.0;
  }

  // 0 when too small for the construction (use area sampling instead).
  double solidAngle() const { return solidAngle_; }

  // The point of the rectangle in direction-space sample u (call only when solidAngle() > 0).
  Vec3d sample(const Vec2d& u) const {
    const double au = u.x() * solidAngle_ + k_;
    const double fu = (std::cos(au) * b0_ - b1_) / std::sin(au);
    double cu = std::copysign(1.0, fu) / std::sqrt(fu * fu + b0_ * b0_);
    cu = std::clamp(cu, -1.0, 1.0);
    double xu = -(cu * z0_) / std::sqrt(std::max(1e-300, 1 - cu * cu));
    xu = std::clamp(xu, x0_, x1_);
    const double d = std::sqrt(xu * xu + z0_ * z0_);
    const double h0 = y0_ / std::sqrt(d * d + y0_ * y0_), h1 = y1_ / std::sqrt(d * d + y1_ * y1_);
    const double hv = h0 + u.y() * (h1 - h0), hv2 = hv * hv;
    const double yv = hv2 < 1 - 1e-12 ? hv * d / std::sqrt(1 - hv2) : y1_;
    return o_ + xu * x_ + std::clamp(yv, y0_, y1_) * y_ + z0_ * z_;
  }

 private:
  Vec3d o_, x_, y_, z_;
  double exLen_ = 0, eyLen_ = 0;
  double x0_ = 0, y0_ = 0, z0_ = 0, x1_ = 0, y1_ = 0;
  double b0_ = 0, b1_ = 0, k_ = 0, solidAngle_ = 0;
};

}  // namespace binsynth
