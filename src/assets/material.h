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
  std::string normalTexture;     // absolute path or empty
  float normalScale = 1.0f;
};

}  // namespace binsynth
