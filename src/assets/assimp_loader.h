#pragma once
#include <filesystem>

#include "assets/triangle_mesh.h"

namespace binsynth {

// PLY, OBJ, STL, FBX, ... through assimp. Node transforms are baked in; coordinates stay in the
// file's own units (the caller scales). Throws InputError naming the file on failure.
Model loadWithAssimp(const std::filesystem::path& file);

}  // namespace binsynth
