#include "render/texture.h"

#include <OpenImageIO/imageio.h>

#include <cmath>

#include "core/shared_cache.h"
#include "image/image_io.h"

namespace binsynth {

Texture::Texture(const std::string& file, bool colour) : img_(readImageFloat(file)) {
  auto in = OIIO::ImageInput::open(file);
  const bool integer = in && !in->spec().format.is_floating_point();
  if (colour && integer)
    for (float& v : img_.pixels) v = srgbToLinear(v);
}

Vec3d Texture::lookup(const Vec2d& uv) const {
  const int W = img_.width, H = img_.height;
  const double x = (uv.x() - std::floor(uv.x())) * W - 0.5, y = (1 - (uv.y() - std::floor(uv.y()))) * H - 0.5;  // v up (glTF/OBJ)
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  auto px = [&](int xi, int yi) {
    xi = ((xi % W) + W) % W;
    yi = ((yi % H) + H) % H;
    Vec3d c;
    for (int k = 0; k < 3; ++k) c[k] = img_.at(xi, yi, std::min(k, img_.channels - 1));
    return c;
  };
  return (1 - fy) * ((1 - fx) * px(x0, y0) + fx * px(x0 + 1, y0)) + fy * ((1 - fx) * px(x0, y0 + 1) + fx * px(x0 + 1, y0 + 1));
}

TextureCache::TextureCache(const Scene& scene) {
  auto load = [&](const std::string& file, bool colour) -> const Texture* {
    if (file.empty()) return nullptr;
    const std::string key = file + (colour ? "|c" : "|n");
    static SharedCache<Texture> shared(kTextureCacheBytes);
    auto it = byFile_.find(key);
    if (it == byFile_.end()) it = byFile_.emplace(key, shared.get(key, [&] { return std::make_shared<const Texture>(file, colour); })).first;
    return it->second.get();
  };
  for (const Material& m : scene.materials) {
    const Texture* base = load(m.baseColorTexture, true);
    if (!base && m.baseColorImage) {
      auto it = inMemory_.find(m.baseColorImage.get());
      if (it == inMemory_.end()) it = inMemory_.emplace(m.baseColorImage.get(), std::make_shared<Texture>(*m.baseColorImage)).first;
      base = it->second.get();
    }
    baseColor_.push_back(base);
    normal_.push_back(load(m.normalTexture, false));
    roughness_.push_back(load(m.roughnessTexture, false));
    metallic_.push_back(load(m.metallicTexture, false));
  }
}


}  // namespace binsynth
