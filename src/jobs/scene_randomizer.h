#pragma once
// The random draws of one dataset scene, each from its own stream deriveSeed(seed, scene,
// purpose): camera poses on the cap above the bin, lights, per-instance part material jitter,
// the bin's material and colour, the floor's texture. Pure functions of (config, Rng).
#include <vector>

#include "config/dataset_config.h"
#include "core/rng.h"
#include "scene/scene.h"

namespace binsynth {

// How many parts of each type go into the scene: the scene's `count` is drawn first (when some
// type shares it), then (parts_from's sample: k) the k types of this scene, then each type's own
// range, then every shared part picks its type by weight.
// With one type this is the single draw uniformInt(count).
std::vector<int> drawPartCounts(Rng& rng, const DatasetConfig& c);

// Camera on a cap within capAngle of the vertical above the bin centre, height above the floor
// in [heightMin, heightMax], looking at the bin centre plus a jitter, with a random roll.
Rigid3d sampleCamera(Rng& rng, const DatasetConfig& c);

// 1-4 (configurable) rect lights above the bin with random intensity and colour temperature,
// plus a constant environment.
std::vector<Light> sampleLights(Rng& rng, const DatasetConfig& c);

// Base colour shifted by +-albedo (all channels alike), roughness by +-roughness.
Material jitterMaterial(Rng& rng, const Material& base, double albedo, double roughness);

// `base` wearing a texture set drawn from `sets`, its repeat from tileMm and a uniform turn.
Material drawTextureSet(Rng& rng, const Material& base, const std::vector<TextureSet>& sets, std::pair<double, double> tileMm);

// With lights.environment_maps: the scene's environment light takes a map drawn from the folder,
// turned about the vertical by a uniform angle (its intensity stays the drawn one).
void drawEnvironmentMap(Rng& rng, const DatasetConfig& c, std::vector<Light>& lights);

// One of the presets, its hue rotated by up to +-hueJitterDeg and its value scaled by
// 1 +- valueJitter (HSV on the linear colour; saturation kept).
Material drawBinMaterial(Rng& rng, const std::vector<Material>& presets, double hueJitterDeg, double valueJitter);

// The floor material with the configured texture: none, procedural, or a file from the folder;
// the texture repeats every tile (mm, drawn in floorTileMm) over a plane of planeSize mm.
Material drawFloorMaterial(Rng& rng, const Material& base, const DatasetConfig& c, const Vec2d& planeSize);

}  // namespace binsynth
