#pragma once
// A part type made ready for the drop: its render surface (what the penetration check
// measures) and collision pieces proven to enclose it, with the config's material constants.
#include <filesystem>

#include "config/physics_config.h"
#include "physics/bin_drop.h"

namespace binsynth {

// Where convex decompositions are cached by default ($XDG_CACHE_HOME or ~/.cache, /binsynth).
std::filesystem::path defaultCacheDir();

PartPhysics makePartPhysics(const PartConfig& part, const DecompositionParams& params, const std::filesystem::path& cacheDir);

}  // namespace binsynth
