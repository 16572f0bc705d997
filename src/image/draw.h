#pragma once
// Small drawing helpers for reports: lines, rectangles, mask overlays and outlines, a depth
// colour map. 8-bit RGB images, clipped to the image.
#include <array>
#include <cstdint>

#include "image/image.h"

namespace binsynth {

using Rgb8 = std::array<uint8_t, 3>;

// A distinct colour per index (golden-angle hues, full saturation).
Rgb8 paletteColor(int index);
// Turbo-like colour map of t in [0, 1].
Rgb8 colormap(double t);

void drawLine(ImageU8& img, double x0, double y0, double x1, double y1, const Rgb8& c, int thickness = 1);
void drawRect(ImageU8& img, int x, int y, int w, int h, const Rgb8& c);
// Blends `c` over the pixels where mask > 0 (alpha in [0, 1]).
void blendMask(ImageU8& img, const ImageU8& mask, const Rgb8& c, double alpha);
// Paints the mask's boundary pixels (set pixels with an unset 4-neighbour).
void drawOutline(ImageU8& img, const ImageU8& mask, const Rgb8& c);
// Depth (16-bit units) -> colours between the [lo, hi] values given; 0 = black.
ImageU8 colorizeDepth(const ImageU16& depth, double lo, double hi);

}  // namespace binsynth
