#include "image/draw.h"

#include <algorithm>
#include <cmath>

#include "core/hsv.h"

namespace binsynth {

Rgb8 paletteColor(int index) {
  const Vec3d c = hsvToRgb(Vec3d(std::fmod(index * 137.50776, 360.0), 0.85, 1.0));
  return {static_cast<uint8_t>(std::lround(255 * c.x())), static_cast<uint8_t>(std::lround(255 * c.y())), static_cast<uint8_t>(std::lround(255 * c.z()))};
}

Rgb8 colormap(double t) {
  t = std::clamp(t, 0.0, 1.0);
  // Turbo, polynomial approximation (Mikhailov 2019).
  const double r = 0.13572138 + t * (4.61539260 + t * (-42.66032258 + t * (132.13108234 + t * (-152.94239396 + t * 59.28637943))));
  const double g = 0.09140261 + t * (2.19418839 + t * (4.84296658 + t * (-14.18503333 + t * (4.27729857 + t * 2.82956604))));
  const double b = 0.10667330 + t * (12.64194608 + t * (-60.58204836 + t * (110.36276771 + t * (-89.90310912 + t * 27.34824973))));
  auto u8 = [](double x) { return static_cast<uint8_t>(std::lround(255 * std::clamp(x, 0.0, 1.0))); };
  return {u8(r), u8(g), u8(b)};
}

namespace {
void put(ImageU8& img, int x, int y, const Rgb8& c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  for (int k = 0; k < 3; ++k) img.at(x, y, k) = c[k];
}
}  // namespace

void drawLine(ImageU8& img, double x0, double y0, double x1, double y1, const Rgb8& c, int thickness) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  if (!(len < 1e5)) return;  // a projection far outside (or NaN): nothing sensible to draw
  const int steps = std::max(1, static_cast<int>(std::ceil(len * 2)));
  const int r = thickness / 2;
  for (int i = 0; i <= steps; ++i) {
    const double s = double(i) / steps;
    const int x = static_cast<int>(std::lround(x0 + s * (x1 - x0))), y = static_cast<int>(std::lround(y0 + s * (y1 - y0)));
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) put(img, x + dx, y + dy, c);
  }
}

void drawRect(ImageU8& img, int x, int y, int w, int h, const Rgb8& c) {
  for (int i = x; i < x + w; ++i) put(img, i, y, c), put(img, i, y + h - 1, c);
  for (int j = y; j < y + h; ++j) put(img, x, j, c), put(img, x + w - 1, j, c);
}

void blendMask(ImageU8& img, const ImageU8& mask, const Rgb8& c, double alpha) {
  if (mask.width != img.width || mask.height != img.height) return;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (mask.at(x, y) > 0)
        for (int k = 0; k < 3; ++k) img.at(x, y, k) = static_cast<uint8_t>(std::lround((1 - alpha) * img.at(x, y, k) + alpha * c[k]));
}

void drawOutline(ImageU8& img, const ImageU8& mask, const Rgb8& c) {
  if (mask.width != img.width || mask.height != img.height) return;
  const int W = mask.width, H = mask.height;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (!mask.at(x, y)) continue;
      const bool edge = x == 0 || y == 0 || x == W - 1 || y == H - 1 || !mask.at(x - 1, y) || !mask.at(x + 1, y) || !mask.at(x, y - 1) || !mask.at(x, y + 1);
      if (edge) put(img, x, y, c);
    }
}

ImageU8 colorizeDepth(const ImageU16& depth, double lo, double hi) {
  ImageU8 out(depth.width, depth.height, 3, 0);
  const double span = std::max(1e-9, hi - lo);
  for (int y = 0; y < depth.height; ++y)
    for (int x = 0; x < depth.width; ++x) {
      const uint16_t d = depth.at(x, y);
      if (d == 0) continue;
      const Rgb8 c = colormap((d - lo) / span);
      for (int k = 0; k < 3; ++k) out.at(x, y, k) = c[k];
    }
  return out;
}

}  // namespace binsynth
