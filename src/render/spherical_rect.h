#pragma once
// Uniform sampling of the solid angle a rectangle subtends at a point (Urena, Fajardo and King
// 2013, "An Area-Preserving Parametrization for Spherical Rectangles"): every sample has pdf
// 1 / solidAngle, so a rect light's direct light carries no 1/r^2 or cosine noise from where
// on the rect the sample fell. Below kMinSolidAngle (a far, small light) the construction loses
// precision and area sampling, then nearly as good, is used: `solidAngle` stays 0 to say so.
#include <algorithm>
#include <cmath>

#include "core/math.h"
#include "core/sin_cos.h"

namespace binsynth {

// A rectangle's corner, its unit edge directions x, y and their lengths, and z = x cross y:
// what does not depend on the point it is seen from (made once per light).
struct RectFrame {
  Vec3d corner = Vec3d::Zero(), x = Vec3d::UnitX(), y = Vec3d::UnitY(), z = Vec3d::UnitZ();
  double lenX = 0, lenY = 0;
  RectFrame() = default;
  // Rectangle corner + [0, 1]^2 x (ex, ey); ex and ey orthogonal.
  RectFrame(const Vec3d& c, const Vec3d& ex, const Vec3d& ey) : corner(c), lenX(ex.norm()), lenY(ey.norm()) {
    x = ex / lenX, y = ey / lenY, z = x.cross(y);
  }
};

class SphericalRect {
 public:
  static constexpr double kMinSolidAngle = 1e-7;  // sr

  SphericalRect(const Vec3d& o, const Vec3d& corner, const Vec3d& ex, const Vec3d& ey) : SphericalRect(o, RectFrame(corner, ex, ey)) {}

  // The rectangle seen from o. In the rectangle's frame, with o at the origin, its corners are
  // (x0|x1, y0|y1, z0), z0 < 0; the normals of the four great-circle edges of the spherical
  // rectangle then have the closed forms below (the cross products of adjacent corner
  // directions, normalised), and the interior angles g0..g3 follow from their dot products.
  SphericalRect(const Vec3d& o, const RectFrame& r) : o_(o), x_(r.x), y_(r.y), z_(r.z) {
    const Vec3d d = r.corner - o;
    x0_ = d.dot(x_), y0_ = d.dot(y_), z0_ = d.dot(z_);
    if (z0_ > 0) z0_ = -z0_, z_ = -z_;
    x1_ = x0_ + r.lenX, y1_ = y0_ + r.lenY;
    if (!(z0_ < 0)) return;  // o in the rect's plane: nothing subtended
    const double zz = z0_ * z0_;
    // 1 / |n_i| of n0 = (0, z0, -y0), n1 = (-z0, 0, x1), n2 = (0, -z0, y1), n3 = (z0, 0, -x0).
    const double i0 = 1 / std::sqrt(zz + y0_ * y0_), i1 = 1 / std::sqrt(zz + x1_ * x1_);
    const double i2 = 1 / std::sqrt(zz + y1_ * y1_), i3 = 1 / std::sqrt(zz + x0_ * x0_);
    const auto angle = [](double c) { return std::acos(std::clamp(c, -1.0, 1.0)); };
    const double g0 = angle(y0_ * x1_ * i0 * i1), g1 = angle(-x1_ * y1_ * i1 * i2);
    const double g2 = angle(x0_ * y1_ * i2 * i3), g3 = angle(-x0_ * y0_ * i3 * i0);
    b0_ = -y0_ * i0, b1_ = y1_ * i2;  // n0.z, n2.z
    k_ = 2 * 3.14159265358979323846 - g2 - g3;
    const double s = g0 + g1 - k_;
    solidAngle_ = s >= kMinSolidAngle && std::isfinite(s) ? s : 0.0;
  }

  // 0 when too small for the construction (use area sampling instead).
  double solidAngle() const { return solidAngle_; }

  // The point of the rectangle in direction-space sample u (call only when solidAngle() > 0).
  // The square roots are merged where the paper's steps allow: with cu = +-1 / sqrt(fu^2 + b0^2),
  // xu = -cu z0 / sqrt(1 - cu^2) = -+z0 / sqrt(fu^2 + b0^2 - 1), and yv = hv d / sqrt(1 - hv^2)
  // = hv sqrt(d^2 / (1 - hv^2)).
  Vec3d sample(const Vec2d& u) const {
    const double au = u.x() * solidAngle_ + k_;
    const SinCos a = sinCos(au);
    const double fu = (a.cos * b0_ - b1_) / a.sin;
    double xu = -std::copysign(1.0, fu) * z0_ / std::sqrt(std::max(1e-300, fu * fu + b0_ * b0_ - 1));
    xu = std::clamp(xu, x0_, x1_);
    const double d2 = xu * xu + z0_ * z0_;
    const double h0 = y0_ / std::sqrt(d2 + y0_ * y0_), h1 = y1_ / std::sqrt(d2 + y1_ * y1_);
    const double hv = h0 + u.y() * (h1 - h0), hv2 = hv * hv;
    const double yv = hv2 < 1 - 1e-12 ? hv * std::sqrt(d2 / (1 - hv2)) : y1_;
    return o_ + xu * x_ + std::clamp(yv, y0_, y1_) * y_ + z0_ * z_;
  }

 private:
  Vec3d o_, x_, y_, z_;
  double x0_ = 0, y0_ = 0, z0_ = 0, x1_ = 0, y1_ = 0;
  double b0_ = 0, b1_ = 0, k_ = 0, solidAngle_ = 0;
};

}  // namespace binsynth
