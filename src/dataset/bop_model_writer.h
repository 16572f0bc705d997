#pragma once
// models/obj_XXXXXX.ply (ASCII, mm, float x y z nx ny nz, uchar-int face lists: the types
// bop_toolkit's inout.load_ply accepts) and models_info.json entries.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "assets/appearance.h"
#include "assets/triangle_mesh.h"

namespace binsynth {

// The PLY file's bytes.
std::string bopPlyText(const Model& model);

// The same with the model's own appearance, as BOP's textured and coloured models carry it:
// uchar red/green/blue per vertex where a part has vertex colours (255 elsewhere), and one
// base-colour texture (comment TextureFile NAME, float texture_u/texture_v per vertex) when the
// textured parts share one, written beside the PLY as `textureName`. Without either (or with
// FileAppearance::Ignore) the bytes of bopPlyText.
struct BopPly {
  std::string text;
  std::string textureSource;  // the texture file to copy, or empty
  std::string textureName;    // its name in models/ (obj_XXXXXX.EXT)
  std::string warning;        // what could not be kept (several textures), or empty
};
BopPly bopPly(const Model& model, FileAppearance appearance, int objId);
// diameter (max distance between vertices), min_x/y/z, size_x/y/z, in mm.
nlohmann::json modelInfo(const Model& model);
// FNV-1a over the vertex positions and triangles: what job records compare to notice an edited mesh.
uint64_t modelContentHash(const Model& model);

// The largest distance between two of `points`: exact up to kExactDiameterPoints points, above
// that at most 0.098 % below it (see the .cpp), in O(n) passes.
constexpr size_t kExactDiameterPoints = 6144;
double vertexDiameter(const std::vector<Vec3d>& points);

}  // namespace binsynth
