#pragma once
// Warps from the unit square and the MIS weight.
#include <algorithm>
#include <cmath>

#include "core/math.h"
#include "core/sin_cos.h"

namespace binsynth {

constexpr double kPi = 3.14159265358979323846;

// Shirley and Chiu's concentric map of the unit square onto the unit disc (area-preserving, low
// distortion: stratified samples stay stratified). The angle is pi/4 t or pi/2 - pi/4 t with
// |t| <= 1, so one quarter-range sin/cos pair places the point.
inline Vec2d concentricDisk(const Vec2d& u) {
  const double a = 2 * u.x() - 1, b = 2 * u.y() - 1;
  if (a == 0 && b == 0) return Vec2d::Zero();
  if (std::abs(a) > std::abs(b)) {
    const SinCos t = sinCosQuarter(kPi / 4 * (b / a));
    return a * Vec2d(t.cos, t.sin);
  }
  const SinCos t = sinCosQuarter(kPi / 4 * (a / b));
  return b * Vec2d(t.sin, t.cos);
}

// Cosine-weighted hemisphere about +z (Malley's method on a concentric disk); pdf = cos / pi.
inline Vec3d sampleCosineHemisphere(const Vec2d& u) {
  const Vec2d d = concentricDisk(u);
  return {d.x(), d.y(), std::sqrt(std::max(0.0, 1 - d.x() * d.x() - d.y() * d.y()))};
}

inline Vec3d sampleUniformSphere(const Vec2d& u) {
  const double z = 1 - 2 * u.x(), r = std::sqrt(std::max(0.0, 1 - z * z));
  const SinCos phi = sinCos(2 * kPi * u.y());
  return {r * phi.cos, r * phi.sin, z};
}

// Uniform in the cone of directions within acos(cosMax) of +z; pdf = 1 / (2 pi (1 - cosMax)).
inline Vec3d sampleUniformCone(const Vec2d& u, double cosMax) {
  const double c = 1 - u.x() * (1 - cosMax), s = std::sqrt(std::max(0.0, 1 - c * c));
  const SinCos phi = sinCos(2 * kPi * u.y());
  return {s * phi.cos, s * phi.sin, c};
}

// A discrete choice made with u in [0, 1) among bins [lo, lo + width): u rescaled to [0, 1)
// within the chosen bin, so that the same number can also place the sample in that bin's
// continuous domain. A stratified 2D point set stays stratified within each choice (Cycles
// picks lights and BSDF closures this way); a separate dimension for the choice would leave
// each choice a random subset of the points.
inline double remapWithin(double u, double lo, double width) {
  return std::clamp((u - lo) / width, 0.0, 0x1.fffffffffffffp-1);
}

// v / |v| with one division instead of three (Eigen's normalized() divides each component):
// the shading code normalises several vectors per path vertex.
inline Vec3d unit(const Vec3d& v) { return v * (1.0 / std::sqrt(v.squaredNorm())); }

inline double powerHeuristic(double a, double b) {
  const double a2 = a * a, b2 = b * b;
  return a2 + b2 > 0 ? a2 / (a2 + b2) : 0.0;
}

// Orthonormal basis with n as z (Duff et al. 2017).
struct Frame {
  Vec3d s, t, n;
  explicit Frame(const Vec3d& normal) : n(normal) {
    const double sign = std::copysign(1.0, n.z());
    const double a = -1.0 / (sign + n.z()), b = n.x() * n.y() * a;
    s = Vec3d(1 + sign * n.x() * n.x() * a, sign * b, -sign * n.x());
    t = Vec3d(b, sign + n.y() * n.y() * a, -n.y());
  }
  Vec3d toLocal(const Vec3d& v) const { return {v.dot(s), v.dot(t), v.dot(n)}; }
  Vec3d toWorld(const Vec3d& v) const { return v.x() * s + v.y() * t + v.z() * n; }
};

inline double luminance(const Vec3d& c) { return 0.2126 * c.x() + 0.7152 * c.y() + 0.0722 * c.z(); }

}  // namespace binsynth
