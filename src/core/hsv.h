#pragma once
// HSV <-> RGB (hue in degrees, saturation and value in [0, 1]), for colour randomisation.
#include <cmath>

#include "core/math.h"

namespace binsynth {

inline Vec3d rgbToHsv(const Vec3d& c) {
  const double mx = c.maxCoeff(), mn = c.minCoeff(), d = mx - mn;
  double h = 0;
  if (d > 0) {
    if (mx == c.x()) h = std::fmod((c.y() - c.z()) / d + 6, 6.0);
    else if (mx == c.y()) h = (c.z() - c.x()) / d + 2;
    else h = (c.x() - c.y()) / d + 4;
  }
  return {h * 60, mx > 0 ? d / mx : 0, mx};
}

inline Vec3d hsvToRgb(const Vec3d& hsv) {
  const double h = std::fmod(std::fmod(hsv.x(), 360.0) + 360.0, 360.0) / 60, s = hsv.y(), v = hsv.z();
  const int i = static_cast<int>(h) % 6;
  const double f = h - std::floor(h), p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (i) {
    case 0: return {v, t, p};
    case 1: return {q, v, p};
    case 2: return {p, v, t};
    case 3: return {p, q, v};
    case 4: return {t, p, v};
    default: return {v, p, q};
  }
}

}  // namespace binsynth
