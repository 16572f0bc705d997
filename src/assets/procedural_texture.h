#pragma once
// Procedural floor / background textures for domain randomisation: checkerboard, tiles with
// grout, wood-like planks and fractal value noise, each in random colours. Linear RGB, square,
// tileable (they repeat seamlessly), deterministic for a given Rng state.
#include <string>

#include "core/rng.h"
#include "image/image.h"

namespace binsynth {

enum class ProceduralPattern { Checker, Tiles, Planks, Noise };
constexpr int kProceduralPatternCount = 4;
const char* proceduralPatternName(ProceduralPattern p);

ImageF proceduralTexture(ProceduralPattern pattern, Rng& rng, int size = 256);
// A pattern drawn uniformly, then its colours.
ImageF randomProceduralTexture(Rng& rng, int size = 256, ProceduralPattern* chosen = nullptr);

}  // namespace binsynth
