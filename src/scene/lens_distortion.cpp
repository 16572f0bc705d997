#include "scene/lens_distortion.h"

#include <algorithm>
#include <cmath>

namespace binsynth {

LensDistortion::LensDistortion(const std::array<double, 8>& coefficients) : c_(coefficients) {
  any_ = std::any_of(c_.begin(), c_.end(), [](double v) { return v != 0; });
  if (!any_) return;
  // Scan the radial map r -> r f(r^2) outward until it stops growing (or the rational
  // denominator reaches 0): within, every distorted radius has one undistorted radius.
  const double step = 1e-3, limit = 10;
  double prev = 0;
  rMax_ = limit;
  for (double r = step; r <= limit; r += step) {
    const double r2 = r * r;
    const double den = 1 + r2 * (c_[5] + r2 * (c_[6] + r2 * c_[7]));
    const double rd = den > 1e-6 ? r * radialFactor(r2) : -1;
    if (!(rd > prev)) {
      rMax_ = r - step;
      break;
    }
    prev = rd;
  }
  rdMax_ = rMax_ * radialFactor(rMax_ * rMax_);
}

double LensDistortion::radialFactor(double r2) const {
  const double num = 1 + r2 * (c_[0] + r2 * (c_[1] + r2 * c_[4]));
  const double den = 1 + r2 * (c_[5] + r2 * (c_[6] + r2 * c_[7]));
  return num / den;
}

Vec2d LensDistortion::distort(const Vec2d& p) const {
  if (!any_) return p;
  const double x = p.x(), y = p.y(), r2 = x * x + y * y, g = radialFactor(r2);
  const double p1 = c_[2], p2 = c_[3];
  return {x * g + 2 * p1 * x * y + p2 * (r2 + 2 * x * x), y * g + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y};
}

Vec2d LensDistortion::undistort(const Vec2d& xd, bool* inDomain) const {
  if (inDomain) *inDomain = true;
  if (!any_) return xd;
  const double p1 = c_[2], p2 = c_[3];
  const double k1 = c_[0], k2 = c_[1], k3 = c_[4], k4 = c_[5], k5 = c_[6], k6 = c_[7];
  // Start from the radial inverse's first-order guess, kept inside the one-to-one disc.
  Vec2d x = xd / std::max(0.1, radialFactor(std::min(xd.squaredNorm(), rMax_ * rMax_)));
  const double rLimit = 0.999 * rMax_;
  if (x.norm() > rLimit) x *= rLimit / x.norm();
  for (int it = 0; it < 40; ++it) {
    const Vec2d f = distort(x) - xd;
    if (f.squaredNorm() < 1e-26) break;
    const double u = x.x(), v = x.y(), r2 = u * u + v * v;
    const double a = 1 + r2 * (k1 + r2 * (k2 + r2 * k3)), b = 1 + r2 * (k4 + r2 * (k5 + r2 * k6));
    const double da = k1 + r2 * (2 * k2 + 3 * k3 * r2), db = k4 + r2 * (2 * k5 + 3 * k6 * r2);
    const double g = a / b, dg = (da * b - a * db) / (b * b);  // d g / d r^2
    Eigen::Matrix2d J;
    J << g + 2 * u * u * dg + 2 * p1 * v + 6 * p2 * u, 2 * u * v * dg + 2 * p1 * u + 2 * p2 * v,  //
        2 * u * v * dg + 2 * p1 * u + 2 * p2 * v, g + 2 * v * v * dg + 6 * p1 * v + 2 * p2 * u;
    const double det = J.determinant();
    if (!(std::abs(det) > 1e-12)) break;
    Vec2d next = x - J.inverse() * f;
    if (next.norm() > rLimit) next = 0.5 * (x + next * (rLimit / next.norm()));  // stay in the disc
    x = next;
  }
  if (inDomain) *inDomain = undistortedInDomain(x) && (distort(x) - xd).norm() < 1e-9;
  return x;
}

bool LensDistortion::distortedInDomain(const Vec2d& xd) const {
  bool ok = true;
  undistort(xd, &ok);
  return ok;
}

}  // namespace binsynth
