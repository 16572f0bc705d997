#pragma once
#include <filesystem>

#include "assets/triangle_mesh.h"

namespace binsynth {

// glTF 2.0 (.gltf/.glb) through tinygltf: node hierarchy baked in, PBR metallic-roughness
// parameters and texture file references kept (images are read later with OpenImageIO).
// Coordinates stay in the file's units (metres by the glTF spec).
Model loadGltf(const std::filesystem::path& file);

}  // namespace binsynth
