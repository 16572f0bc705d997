#pragma once
// PBR texture sets from a folder, in the ambientCG / cc_textures layout that BlenderProc's
// load_ccmaterials reads: DIR/NAME/NAME_Color.EXT (required), NAME_Roughness, NAME_Metalness,
// NAME_NormalGL (OpenGL, green = +v) or NAME_NormalDX (DirectX, green = -v); other maps
// (_Displacement, _AmbientOcclusion, ...) are ignored. EXT: png, jpg, jpeg, exr, tif, tiff.
#include <filesystem>
#include <string>
#include <vector>

#include "assets/material.h"

namespace binsynth {

struct TextureSet {
  std::string name;
  std::string color, roughness, metalness, normal;  // absolute paths; all but color may be empty
  bool normalDirectX = false;
};

// The sets of `dir`, sorted by name (so that draws do not depend on directory order). Returns
// why not in `problem` (no folder, no set, an image that does not decode), else fills `sets`.
std::string scanTextureSets(const std::filesystem::path& dir, std::vector<TextureSet>& sets);

// `base` dressed with a set: the set's colour (the base colour becomes white), roughness and
// metalness maps (factors 1; without a map the base's value stays), its normal map; projected
// onto the mesh by object-space box projection with one repeat per tileMm, turned by rotationDeg.
Material applyTextureSet(const Material& base, const TextureSet& set, double tileMm, double rotationDeg);

}  // namespace binsynth
