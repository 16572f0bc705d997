#pragma once
// Material textures, loaded once before rendering (OpenImageIO), sampled bilinearly with
// wrapping. 8-bit colour textures are sRGB-decoded; float (EXR/HDR) ones are taken as linear.
#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "core/math.h"
#include "image/image.h"
#include "scene/scene.h"

namespace binsynth {

// Each texture keeps a mip chain (2x2 box averages, in linear values; 8-bit levels re-encoded
// as the file is): a lookup with a footprint (the square of its width in uv units, squared to
// spare a square root per hit; 0 = the finest level) reads the level whose texels are at most
// that wide, so that far and indirect hits read small,
// cache-resident levels and see the texture prefiltered.
class Texture {
 public:
  Texture(const std::string& file, bool colour);
  explicit Texture(ImageF linear);
  Vec3d lookup(const Vec2d& uv, double footprintSq = 0) const;
  double lookupChannel(const Vec2d& uv, int channel, double footprintSq = 0) const;  // one channel (the last one if the image has fewer)
  size_t bytes() const;

 private:
  // 8-bit files stay 8-bit (a quarter of the memory, and of the cache misses of incoherent
  // lookups), decoded through a table of the values a float image would hold; others are float.
  std::vector<ImageF> img_;
  std::vector<ImageU8> bytes_;
  float table_[256] = {};
};

// A box projection (Material::projectionTileMm > 0): the uv of model-space point `p` on a face
// whose model-space geometric normal is `ng` (the two axes across its dominant axis, one repeat
// per tile, turned by the material's angle), and in `tangent` the model-space direction of
// increasing u. Linear over a triangle, so its corners' values interpolate to any hit's.
inline Vec2d boxProjection(const Material& m, const Vec3d& p, const Vec3d& ng, Vec3d& tangent) {
  const double n[3] = {std::abs(ng.x()), std::abs(ng.y()), std::abs(ng.z())};
  const int axis = n[0] >= n[1] && n[0] >= n[2] ? 0 : (n[1] >= n[2] ? 1 : 2);
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  const double c = m.uvRotationCos, sn = m.uvRotationSin;
  const double perTile = 1.0 / m.projectionTileMm;
  const double x = p[a1] * perTile, y = p[a2] * perTile;
  tangent = Vec3d::Zero();
  tangent[a1] = c, tangent[a2] = -sn;
  return {c * x - sn * y, sn * x + c * y};
}

// A material's maps at one uv: the factors its textures give (1 where it has none) and the
// tangent-space normal (from [0, 1] texel values) where it has a normal map.
struct MapValues {
  Vec3d color{1, 1, 1};
  Vec3d normal{0, 0, 0};  // OpenGL convention (green = +v), a DirectX map's green flipped
  double roughness = 1, metallic = 1;
};

// A material's 8-bit maps of one size interleaved texel by texel (colour RGB, normal XYZ,
// roughness, metallic: 8 bytes), so that one bilinear lookup reads two cache lines instead of two
// per map. Values are the separate Textures' lookups up to float rounding.
struct MapFiles {
  std::string color, normal, roughness, metallic;  // empty where the material has no such map
  int roughnessChannel = 0, metallicChannel = 0;
  bool normalGreenDown = false;  // a DirectX normal map: stored flipped, as an OpenGL one
  int count() const { return !color.empty() + !normal.empty() + !roughness.empty() + !metallic.empty(); }
  std::string key() const;
};

class PackedMaps {
 public:
  // Empty (bytes() == 0) where the files are not all 8-bit of one size.
  explicit PackedMaps(const MapFiles& files);
  bool empty() const { return texels_.empty(); }
  void sample(const Vec2d& uv, double footprintSq, MapValues& out) const;
  size_t bytes() const;

 private:
  std::vector<ImageU8> texels_;  // 8 channels, a mip chain
  bool color_ = false, normal_ = false, roughness_ = false, metallic_ = false;
  float srgb_[256] = {}, linear_[256] = {};
};

// The maps one material wears, looked up together: packed, or one Texture each.
class MaterialMaps {
 public:
  bool any() const { return hasColor || hasNormal || hasRoughness || hasMetallic; }
  MapValues sample(const Vec2d& uv, double footprintSq = 0) const;

  bool hasColor = false, hasNormal = false, hasRoughness = false, hasMetallic = false;
  std::shared_ptr<const PackedMaps> packed;  // or:
  const Texture *color = nullptr, *normal = nullptr, *roughness = nullptr, *metallic = nullptr;
  int roughnessChannel = 0, metallicChannel = 0;
  bool normalGreenDown = false;  // the unpacked normal map is a DirectX one
};

// Texture files are decoded once per process and shared by every scene that uses them (a cache
// of at most this many bytes; older, unused textures are dropped first).
constexpr size_t kTextureCacheBytes = size_t(2) << 30;

class TextureCache {
 public:
  explicit TextureCache(const Scene& scene);  // every texture the materials name (from the process-wide cache)
  const MaterialMaps& maps(int material) const { return maps_[static_cast<size_t>(material)]; }

 private:
  std::map<std::string, std::shared_ptr<const Texture>> byFile_;
  std::map<const ImageF*, std::shared_ptr<Texture>> inMemory_;
  std::vector<MaterialMaps> maps_;
};

}  // namespace binsynth
