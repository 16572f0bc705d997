#include "assets/procedural_texture.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/hsv.h"
#include "core/math.h"

namespace binsynth {

const char* proceduralPatternName(ProceduralPattern p) {
  switch (p) {
    case ProceduralPattern::Checker: return "checker";
    case ProceduralPattern::Tiles: return "tiles";
    case ProceduralPattern::Planks: return "planks";
    case ProceduralPattern::Noise: return "noise";
  }
  return "?";
}

namespace {

// A colour of random hue with saturation and value in the given ranges (linear RGB).
Vec3d randomColour(Rng& rng, double sMin, double sMax, double vMin, double vMax) {
  const double h = rng.uniform() * 360, s = rng.uniform(sMin, sMax), v = rng.uniform(vMin, vMax);
  return hsvToRgb(Vec3d(h, s, v)).array().pow(2.2).matrix();  // HSV taken as sRGB-like, stored linear
}

// Tileable value noise: a periodic lattice of random values, smoothly interpolated.
class PeriodicNoise {
 public:
  PeriodicNoise(Rng& rng, int period) : n_(period), v_(static_cast<size_t>(period) * period) {
    for (double& x : v_) x = rng.uniform();
  }
  double at(double x, double y) const {  // x, y in lattice units
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double fx = smooth(x - x0), fy = smooth(y - y0);
    auto g = [&](int i, int j) { return v_[static_cast<size_t>(((j % n_) + n_) % n_) * n_ + ((i % n_) + n_) % n_]; };
    return (1 - fy) * ((1 - fx) * g(x0, y0) + fx * g(x0 + 1, y0)) + fy * ((1 - fx) * g(x0, y0 + 1) + fx * g(x0 + 1, y0 + 1));
  }

 private:
  static double smooth(double t) { return t * t * (3 - 2 * t); }
  int n_;
  std::vector<double> v_;
};

// Fractal sum of octaves, in [0, 1); every octave's period divides the image: tileable.
double fbm(const std::vector<PeriodicNoise>& octaves, double u, double v) {
  double sum = 0, amp = 0.5, norm = 0;
  int period = 4;
  for (const PeriodicNoise& o : octaves) {
    sum += amp * o.at(u * period, v * period);
    norm += amp;
    amp *= 0.5;
    period *= 2;
  }
  return sum / norm;
}

}  // namespace

ImageF proceduralTexture(ProceduralPattern pattern, Rng& rng, int size) {
  ImageF img(size, size, 3, 0.0f);
  const Vec3d a = randomColour(rng, 0.0, 0.6, 0.15, 0.9), b = randomColour(rng, 0.0, 0.6, 0.15, 0.9);
  std::vector<PeriodicNoise> octaves;
  for (int o = 0, period = 4; o < 5; ++o, period *= 2) octaves.emplace_back(rng, period);
  const int cells = 2 * static_cast<int>(rng.uniformInt(1, 4));  // even: the checker tiles seamlessly
  const double grout = rng.uniform(0.03, 0.1), grain = rng.uniform(0.05, 0.3);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double u = (x + 0.5) / size, v = (y + 0.5) / size;
      const double n = fbm(octaves, u, v);
      Vec3d c = Vec3d::Zero();
      switch (pattern) {
        case ProceduralPattern::Checker: {
          const bool odd = (static_cast<int>(u * cells) + static_cast<int>(v * cells)) % 2;
          c = (odd ? a : b) * (1 - grain + 2 * grain * n);
          break;
        }
        case ProceduralPattern::Tiles: {
          const double fu = u * cells - std::floor(u * cells), fv = v * cells - std::floor(v * cells);
          const bool line = fu < grout || fv < grout;
          c = line ? Vec3d(b * 0.5) : Vec3d(a * (1 - grain + 2 * grain * n));
          break;
        }
        case ProceduralPattern::Planks: {
          // Rows of planks of varying shade; grain stretched along the plank.
          const int row = static_cast<int>(v * cells);
          const double fv = v * cells - row;
          const double stretched = octaves[0].at(u * 4 + row * 1.37, v * 64);  // period 4: seamless
          const bool gap = fv < grout * 0.5;
          const double shade = 0.8 + 0.4 * (((row * 7919) % 13) / 13.0);
          c = gap ? Vec3d(a * 0.3) : Vec3d(a * shade * (1 - grain + 2 * grain * stretched));
          break;
        }
        case ProceduralPattern::Noise: c = a + (b - a) * std::clamp((n - 0.3) / 0.4, 0.0, 1.0); break;
      }
      for (int k = 0; k < 3; ++k) img.at(x, y, k) = static_cast<float>(std::clamp(c[k], 0.0, 1.0));
    }
  return img;
}

ImageF randomProceduralTexture(Rng& rng, int size, ProceduralPattern* chosen) {
  const auto p = static_cast<ProceduralPattern>(rng.uniformInt(0, kProceduralPatternCount - 1));
  if (chosen) *chosen = p;
  return proceduralTexture(p, rng, size);
}

}  // namespace binsynth
