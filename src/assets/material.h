#pragma once
// Principled material parameters (a subset of Disney/glTF metallic-roughness). Colours are linear.
#include <memory>
#include <string>

#include "core/math.h"
#include "image/image.h"

namespace binsynth {

struct Material {
  std::string name;
  Vec3f baseColor{0.5f, 0.5f, 0.5f};
  float roughness = 0.5f;  // perceptual roughness; GGX alpha = roughness^2
  float metallic = 0.0f;
  float ior = 1.5f;        // dielectric specular via Fresnel; 1.5 = glTF's 4% at normal incidence
  float specular = 1.0f;   // scales the dielectric specular lobe (0 = pure Lambert)
  std::string baseColorTexture;  // absolute path or empty
  // In-memory linear RGB base colour texture (procedural floors), used when no file is named.
  std::shared_ptr<const ImageF> baseColorImage;
  Vec2f uvScale{1.0f, 1.0f};     // texture repeats: uv is multiplied by this before lookups
  std::string normalTexture;     // absolute path or empty (tangent space, OpenGL: green = +v)
  float normalScale = 1.0f;
  // Roughness and metallic maps (linear), multiplying the factors above: one channel of a file
  // (glTF's metallicRoughness texture: roughness in G = 1, metallic in B = 2; a PBR set's
  // separate maps: R = 0).
  std::string roughnessTexture, metallicTexture;
  int roughnessChannel = 0, metallicChannel = 0;
  // The base colour is multiplied by the mesh's interpolated vertex colours (sRGB in the file,
  // linear when interpolated), where the mesh has them.
  bool vertexColors = false;
  // Box projection (texture sets on bins, floors, parts): uv from the object-space position on
  // the two axes across the face's dominant normal axis, one repeat per projectionTileMm, turned
  // by the angle whose cosine and sine are uvRotationCos/Sin; 0 = the mesh's own UVs.
  float projectionTileMm = 0;
  double uvRotationCos = 1, uvRotationSin = 0;
  bool normalGreenDown = false;  // a DirectX normal map (green = -v)
  // Which factors the file itself stated (glTF always does; an MTL may), for mixing a file's
  // material with a preset (assets/appearance.h).
  bool fileRoughness = false, fileMetallic = false;
};

}  // namespace binsynth
