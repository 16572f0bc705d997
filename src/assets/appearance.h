#pragma once
// A part's look from its own file, with a material preset filling in what the file lacks
// (docs/dataset.md, "Parts' own colours and textures"):
//  - a part whose file names a material (OBJ + MTL, glTF, a PLY's TextureFile) takes its base
//    colour, base-colour, normal, roughness and metallic textures, and the roughness and
//    metallic factors the file states; the preset gives the rest (roughness and metallic of an
//    MTL or PLY, ior, specular);
//  - a mesh with vertex colours renders them as its base colour (the preset's roughness and
//    metallic; a file material's base colour, if any, multiplies them);
//  - Ignore keeps the preset on every part, as if the file had neither.
#include <string>
#include <vector>

#include "assets/triangle_mesh.h"

namespace binsynth {

enum class FileAppearance { Use, Ignore };

// One material per model part.
std::vector<Material> partMaterials(const Model& model, const Material& preset, FileAppearance mode);

// Whether the model carries an appearance of its own (vertex colours or a file material).
bool hasFileAppearance(const Model& model);

// Every texture file the model's materials name.
std::vector<std::string> modelTextureFiles(const Model& model);

}  // namespace binsynth
