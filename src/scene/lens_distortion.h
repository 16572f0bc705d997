#pragma once
// Lens distortion of a camera (docs/sensors.md, "Radial distortion"): OpenCV's model and
// coefficient order (k1, k2, p1, p2, k3, k4, k5, k6), acting on normalised image coordinates
// (x, y) = (X/Z, Y/Z) of the undistorted pinhole camera. With r^2 = x^2 + y^2:
//   x_d = x (1 + k1 r^2 + k2 r^4 + k3 r^6) / (1 + k4 r^2 + k5 r^4 + k6 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2)
//   y_d = y (same factor) + p1 (r^2 + 2 y^2) + 2 p2 x y
// and the pixel is (fx x_d + cx, fy y_d + cy). The images are distorted; K stays the undistorted
// model, as in OpenCV's calibration output.
#include <array>

#include "core/math.h"

namespace binsynth {

class LensDistortion {
 public:
  LensDistortion() = default;
  // OpenCV's order: k1, k2, p1, p2, k3, k4, k5, k6 (unused ones 0).
  explicit LensDistortion(const std::array<double, 8>& coefficients);

  bool any() const { return any_; }
  const std::array<double, 8>& coefficients() const { return c_; }
  // Whether the coefficients use the rational terms k4..k6 (then 8 are written, else 5).
  bool rational() const { return c_[5] != 0 || c_[6] != 0 || c_[7] != 0; }

  // Undistorted normalised point -> distorted normalised point.
  Vec2d distort(const Vec2d& xy) const;
  // Distorted normalised point -> the undistorted one, by Newton's method (exact to ~1e-12).
  // Outside the region where the model is one-to-one (validRadius) the result is clamped to it.
  // `inDomain` (optional) tells whether xd has an undistorted point (see distortedInDomain).
  Vec2d undistort(const Vec2d& xd, bool* inDomain = nullptr) const;
  // The model is one-to-one for undistorted radii below this (where the radial map r -> r f(r)
  // stops growing, or 10 = 84 degrees off axis); distorted points beyond the image of that
  // circle have no undistorted point.
  double validRadius() const { return rMax_; }
  double validDistortedRadius() const { return rdMax_; }
  bool undistortedInDomain(const Vec2d& xy) const { return xy.squaredNorm() < rMax_ * rMax_; }
  bool distortedInDomain(const Vec2d& xd) const;

 private:
  double radialFactor(double r2) const;
  std::array<double, 8> c_{};
  bool any_ = false;
  double rMax_ = 1e9, rdMax_ = 1e9;
};

}  // namespace binsynth
