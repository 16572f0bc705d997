#pragma once
// Material textures, loaded once before rendering (OpenImageIO), sampled bilinearly with
// wrapping. 8-bit colour textures are sRGB-decoded; float (EXR/HDR) ones are taken as linear.
#include <map>
#include <memory>
#include <string>

#include "core/math.h"
#include "image/image.h"
#include "scene/scene.h"

namespace binsynth {

class Texture {
 public:
  Texture(const std::string& file, bool colour);
  explicit Texture(ImageF linear) : img_(std::move(linear)) {}
  Vec3d lookup(const Vec2d& uv) const;
  double lookupChannel(const Vec2d& uv, int channel) const;  // one channel (the last one if the image has fewer)
  size_t bytes() const { return img_.pixels.size() * sizeof(float) + bytes_.pixels.size(); }

 private:
  // 8-bit files stay 8-bit (a quarter of the memory, and of the cache misses of incoherent
  // lookups), decoded through a table of the values a float image would hold; others are float.
  ImageF img_;
  ImageU8 bytes_;
  float table_[256] = {};
};

// Texture files are decoded once per process and shared by every scene that uses them (a cache
// of at most this many bytes; older, unused textures are dropped first).
constexpr size_t kTextureCacheBytes = size_t(2) << 30;

class TextureCache {
 public:
  explicit TextureCache(const Scene& scene);  // every texture the materials name (from the process-wide cache)
  const Texture* baseColor(int material) const { return baseColor_[static_cast<size_t>(material)]; }
  const Texture* normalMap(int material) const { return normal_[static_cast<size_t>(material)]; }
  const Texture* roughness(int material) const { return roughness_[static_cast<size_t>(material)]; }
  const Texture* metallic(int material) const { return metallic_[static_cast<size_t>(material)]; }

 private:
  std::map<std::string, std::shared_ptr<const Texture>> byFile_;
  std::map<const ImageF*, std::shared_ptr<Texture>> inMemory_;
  std::vector<const Texture*> baseColor_, normal_, roughness_, metallic_;
};

}  // namespace binsynth
