#include "render/texture.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>

#include "core/shared_cache.h"
#include "image/image_io.h"

namespace binsynth {

Texture::Texture(const std::string& file, bool colour) {
  auto in = OIIO::ImageInput::open(file);
  const OIIO::TypeDesc format = in ? in->spec().format : OIIO::TypeDesc::FLOAT;
  if (in) in->close();
  if (format == OIIO::TypeDesc::UINT8) {
    bytes_ = readImageU8(file);
    // OpenImageIO converts 8-bit values to float as v * (1 / 255.f): the same values here.
    for (int v = 0; v < 256; ++v) table_[v] = colour ? srgbToLinear(v * (1.0f / 255.0f)) : v * (1.0f / 255.0f);
    return;
  }
  img_ = readImageFloat(file);
  if (colour && !format.is_floating_point())
    for (float& v : img_.pixels) v = srgbToLinear(v);
}

namespace {

// The four texels around uv (bilinear, wrapping) and their weights, as Texture::lookup uses them.
template <class T>
struct Taps {
  const T *p00, *p10, *p01, *p11;
  double fx, fy;
};

template <class T>
Taps<T> tapsAt(const Image<T>& img, const Vec2d& uv) {
  const int W = img.width, H = img.height;
  const double x = (uv.x() - std::floor(uv.x())) * W - 0.5, y = (1 - (uv.y() - std::floor(uv.y()))) * H - 0.5;  // v up (OBJ, PLY)
  int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  // x in [-0.5, W - 0.5]: x0 in [-1, W - 1] (y likewise); wrap without a division.
  int x1 = x0 + 1, y1 = y0 + 1;
  if (x0 < 0) x0 += W;
  if (x1 >= W) x1 -= W;
  if (y0 < 0) y0 += H;
  if (y1 >= H) y1 -= H;
  x0 = std::clamp(x0, 0, W - 1), x1 = std::clamp(x1, 0, W - 1), y0 = std::clamp(y0, 0, H - 1), y1 = std::clamp(y1, 0, H - 1);
  const int c = img.channels;
  const T* d = img.pixels.data();
  auto at = [&](int xi, int yi) { return d + (static_cast<size_t>(yi) * W + xi) * c; };
  return {at(x0, y0), at(x1, y0), at(x0, y1), at(x1, y1), fx, fy};
}

double blend(const Taps<float>& t, int k) {
  return (1 - t.fy) * ((1 - t.fx) * t.p00[k] + t.fx * t.p10[k]) + t.fy * ((1 - t.fx) * t.p01[k] + t.fx * t.p11[k]);
}

double blend(const Taps<uint8_t>& t, int k, const float* table) {
  return (1 - t.fy) * ((1 - t.fx) * table[t.p00[k]] + t.fx * table[t.p10[k]]) + t.fy * ((1 - t.fx) * table[t.p01[k]] + t.fx * table[t.p11[k]]);
}

}  // namespace

Vec3d Texture::lookup(const Vec2d& uv) const {
  if (!bytes_.pixels.empty()) {
    const Taps<uint8_t> t = tapsAt(bytes_, uv);
    const int last = bytes_.channels - 1;
    return {blend(t, 0, table_), blend(t, std::min(1, last), table_), blend(t, std::min(2, last), table_)};
  }
  const Taps<float> t = tapsAt(img_, uv);
  const int last = img_.channels - 1;
  return {blend(t, 0), blend(t, std::min(1, last)), blend(t, std::min(2, last))};
}

double Texture::lookupChannel(const Vec2d& uv, int channel) const {
  if (!bytes_.pixels.empty()) return blend(tapsAt(bytes_, uv), std::min(channel, bytes_.channels - 1), table_);
  return blend(tapsAt(img_, uv), std::min(channel, img_.channels - 1));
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
