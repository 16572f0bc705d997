#include "render/texture.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/error.h"
#include "core/shared_cache.h"
#include "image/image_io.h"

namespace binsynth {

namespace {

// The four texels around uv (bilinear, wrapping) and their weights, as Texture::lookup uses them.
template <class T>
struct Taps {
  const T *p00, *p10, *p01, *p11;
  double fx, fy;
};

// floor(v) through integer conversion (std::floor is a libm call without SSE4.1, and lookups
// run per hit); the same value for |v| < 2^52, 0 for NaN and beyond.
inline double floorOf(double v) {
  if (!(std::abs(v) < 4.5e15)) return v == v ? v : 0.0;
  const double t = static_cast<double>(static_cast<int64_t>(v));
  return t > v ? t - 1 : t;
}

template <class T>
Taps<T> tapsAt(const Image<T>& img, const Vec2d& uv) {
  const int W = img.width, H = img.height;
  const double x = (uv.x() - floorOf(uv.x())) * W - 0.5, y = (1 - (uv.y() - floorOf(uv.y()))) * H - 0.5;  // v up (OBJ, PLY)
  int x0 = static_cast<int>(floorOf(x)), y0 = static_cast<int>(floorOf(y));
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


// The next mip level: per channel k, `average(k, four texels)` of each 2x2 block (the last row or
// column of an odd size folds into its neighbour's).
template <class T, class Average>
Image<T> halve(const Image<T>& a, const Average& average) {
  const int w = std::max(1, a.width / 2), h = std::max(1, a.height / 2), c = a.channels;
  Image<T> b(w, h, c);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int x0 = std::min(2 * x, a.width - 1), x1 = std::min(2 * x + 1, a.width - 1);
      const int y0 = std::min(2 * y, a.height - 1), y1 = std::min(2 * y + 1, a.height - 1);
      for (int k = 0; k < c; ++k) b.at(x, y, k) = average(k, a.at(x0, y0, k), a.at(x1, y0, k), a.at(x0, y1, k), a.at(x1, y1, k));
    }
  return b;
}

// Float levels average linear values.
ImageF halve(const ImageF& a) {
  return halve(a, [](int, float p, float q, float r, float t) { return 0.25f * (p + q + r + t); });
}

// 8-bit levels: decoded through `decode` per channel (sRGB or linear tables), averaged, encoded
// back (sRGB channels with linearToSrgb8, the others rounded).
ImageU8 halve(const ImageU8& a, const std::vector<const float*>& decode, const std::vector<bool>& srgb) {
  return halve(a, [&](int k, uint8_t p, uint8_t q, uint8_t r, uint8_t t) {
    const float* d = decode[static_cast<size_t>(k)];
    const float v = 0.25f * (d[p] + d[q] + d[r] + d[t]);
    return srgb[static_cast<size_t>(k)] ? linearToSrgb8(v) : static_cast<uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
  });
}

template <class T, class Halve>
std::vector<Image<T>> mipChain(Image<T> base, const Halve& halveOnce) {
  std::vector<Image<T>> levels;
  levels.push_back(std::move(base));
  while (levels.back().width > 1 || levels.back().height > 1) levels.push_back(halveOnce(levels.back()));
  return levels;
}

// The level whose texels are at most the footprint (uv units) wide: floor(log2(footprint x the
// finest level's larger size)) = floor(floor(log2(that squared)) / 2), the finest where the
// footprint is under two texels.
template <class T>
const Image<T>& levelFor(const std::vector<Image<T>>& levels, double footprintSq) {
  const double size = std::max(levels[0].width, levels[0].height);
  const double texelsSq = footprintSq * size * size;
  if (levels.size() == 1 || !(texelsSq >= 4)) return levels[0];
  return levels[std::min(static_cast<size_t>(std::ilogb(texelsSq) / 2), levels.size() - 1)];
}

template <class T>
size_t chainBytes(const std::vector<Image<T>>& levels) {
  size_t n = 0;
  for (const Image<T>& l : levels) n += l.pixels.size() * sizeof(T);
  return n;
}

}  // namespace

Texture::Texture(const std::string& file, bool colour) {
  auto in = OIIO::ImageInput::open(file);
  const OIIO::TypeDesc format = in ? in->spec().format : OIIO::TypeDesc::FLOAT;
  if (in) in->close();
  if (format == OIIO::TypeDesc::UINT8) {
    ImageU8 base = readImageU8(file);
    // OpenImageIO converts 8-bit values to float as v * (1 / 255.f): the same values here.
    for (int v = 0; v < 256; ++v) table_[v] = colour ? srgbToLinear(v * (1.0f / 255.0f)) : v * (1.0f / 255.0f);
    const std::vector<const float*> decode(static_cast<size_t>(base.channels), table_);
    const std::vector<bool> srgb(static_cast<size_t>(base.channels), colour);
    bytes_ = mipChain(std::move(base), [&](const ImageU8& a) { return halve(a, decode, srgb); });
    return;
  }
  ImageF base = readImageFloat(file);
  if (colour && !format.is_floating_point())
    for (float& v : base.pixels) v = srgbToLinear(v);
  img_ = mipChain(std::move(base), [](const ImageF& a) { return halve(a); });
}

Texture::Texture(ImageF linear) : img_(mipChain(std::move(linear), [](const ImageF& a) { return halve(a); })) {}

size_t Texture::bytes() const { return chainBytes(img_) + chainBytes(bytes_); }

Vec3d Texture::lookup(const Vec2d& uv, double footprintSq) const {
  if (!bytes_.empty()) {
    const Taps<uint8_t> t = tapsAt(levelFor(bytes_, footprintSq), uv);
    const int last = bytes_[0].channels - 1;
    return {blend(t, 0, table_), blend(t, std::min(1, last), table_), blend(t, std::min(2, last), table_)};
  }
  const Taps<float> t = tapsAt(levelFor(img_, footprintSq), uv);
  const int last = img_[0].channels - 1;
  return {blend(t, 0), blend(t, std::min(1, last)), blend(t, std::min(2, last))};
}

double Texture::lookupChannel(const Vec2d& uv, int channel, double footprintSq) const {
  if (!bytes_.empty()) return blend(tapsAt(levelFor(bytes_, footprintSq), uv), std::min(channel, bytes_[0].channels - 1), table_);
  return blend(tapsAt(levelFor(img_, footprintSq), uv), std::min(channel, img_[0].channels - 1));
}

std::string MapFiles::key() const {
  return color + "|" + normal + (normalGreenDown ? ":dx" : "") + "|" + roughness + ":" + std::to_string(roughnessChannel) + "|" + metallic + ":" + std::to_string(metallicChannel);
}

PackedMaps::PackedMaps(const MapFiles& f) {
  const std::string* files[4] = {&f.color, &f.normal, &f.roughness, &f.metallic};
  int W = -1, H = -1;
  for (const std::string* file : files) {
    if (file->empty()) continue;
    auto in = OIIO::ImageInput::open(*file);
    if (!in) return;  // the separate Texture says why
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.format != OIIO::TypeDesc::UINT8 || (W >= 0 && (spec.width != W || spec.height != H))) return;
    W = spec.width, H = spec.height;
  }
  std::map<std::string, ImageU8> read;
  auto image = [&](const std::string& file) -> const ImageU8& {
    auto it = read.find(file);
    if (it == read.end()) it = read.emplace(file, readImageU8(file)).first;
    return it->second;
  };
  ImageU8 texels(W, H, 8);
  // Roles: the first texel channel of each and the file channel it takes (as Texture's lookups
  // clamp the channel to the file's last).
  auto fill = [&](const std::string& file, int first, int count, int channel) {
    const ImageU8& img = image(file);
    if (img.width != W || img.height != H) throw InputError(file + ": size changed while reading");
    const size_t n = static_cast<size_t>(W) * H;
    for (int k = 0; k < count; ++k) {
      const int c = std::min(count == 1 ? channel : k, img.channels - 1);
      // A DirectX map's green is stored flipped (255 - g = the OpenGL map's value, so that both
      // conventions give the same levels).
      const bool flip = first == 3 && k == 1 && f.normalGreenDown;
      for (size_t i = 0; i < n; ++i) {
        const uint8_t v = img.pixels[i * img.channels + c];
        texels.pixels[i * 8 + first + k] = flip ? static_cast<uint8_t>(255 - v) : v;
      }
    }
  };
  if ((color_ = !f.color.empty())) fill(f.color, 0, 3, 0);
  if ((normal_ = !f.normal.empty())) fill(f.normal, 3, 3, 0);
  if ((roughness_ = !f.roughness.empty())) fill(f.roughness, 6, 1, f.roughnessChannel);
  if ((metallic_ = !f.metallic.empty())) fill(f.metallic, 7, 1, f.metallicChannel);
  for (int v = 0; v < 256; ++v) srgb_[v] = srgbToLinear(v * (1.0f / 255.0f)), linear_[v] = v * (1.0f / 255.0f);  // linear_: for the mips
  std::vector<const float*> decode(8, linear_);
  std::vector<bool> srgb(8, false);
  for (int k = 0; k < 3; ++k) decode[static_cast<size_t>(k)] = srgb_, srgb[static_cast<size_t>(k)] = true;
  texels_ = mipChain(std::move(texels), [&](const ImageU8& a) { return halve(a, decode, srgb); });
}

size_t PackedMaps::bytes() const { return chainBytes(texels_); }

void PackedMaps::sample(const Vec2d& uv, double footprintSq, MapValues& out) const {
  const Taps<uint8_t> t = tapsAt(levelFor(texels_, footprintSq), uv);
  // The four weights once, in float (a texel holds 8 bits): the linear channels blend their raw
  // values, scaled once.
  const float fx = static_cast<float>(t.fx), fy = static_cast<float>(t.fy);
  const float w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy), w01 = (1 - fx) * fy, w11 = fx * fy;
  auto decoded = [&](int k) { return w00 * srgb_[t.p00[k]] + w10 * srgb_[t.p10[k]] + w01 * srgb_[t.p01[k]] + w11 * srgb_[t.p11[k]]; };
  auto raw = [&](int k) { return (w00 * t.p00[k] + w10 * t.p10[k] + w01 * t.p01[k] + w11 * t.p11[k]) * (1.0f / 255.0f); };
  if (color_) out.color = Vec3d(decoded(0), decoded(1), decoded(2));
  if (normal_) out.normal = Vec3d(raw(3), raw(4), raw(5));
  if (roughness_) out.roughness = raw(6);
  if (metallic_) out.metallic = raw(7);
}

MapValues MaterialMaps::sample(const Vec2d& uv, double footprintSq) const {
  MapValues v;
  if (packed) packed->sample(uv, footprintSq, v);
  if (color) v.color = color->lookup(uv, footprintSq);
  if (normal) {
    v.normal = normal->lookup(uv, footprintSq);
    if (normalGreenDown) v.normal.y() = 1 - v.normal.y();
  }
  if (roughness) v.roughness = roughness->lookupChannel(uv, roughnessChannel, footprintSq);
  if (metallic) v.metallic = metallic->lookupChannel(uv, metallicChannel, footprintSq);
  return v;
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
  static SharedCache<PackedMaps> packs(kTextureCacheBytes);
  for (const Material& m : scene.materials) {
    MapFiles f{m.baseColorTexture, m.normalTexture, m.roughnessTexture, m.metallicTexture, m.roughnessChannel, m.metallicChannel, m.normalGreenDown};
    MaterialMaps mm;
    mm.roughnessChannel = m.roughnessChannel, mm.metallicChannel = m.metallicChannel, mm.normalGreenDown = m.normalGreenDown;
    if (f.count() >= 2) {
      auto p = packs.get(f.key(), [&] { return std::make_shared<const PackedMaps>(f); });
      if (!p->empty()) mm.packed = p, f = MapFiles{};
    }
    mm.color = load(f.color, true);
    if (m.baseColorTexture.empty() && m.baseColorImage) {  // a procedural floor
      auto it = inMemory_.find(m.baseColorImage.get());
      if (it == inMemory_.end()) it = inMemory_.emplace(m.baseColorImage.get(), std::make_shared<Texture>(*m.baseColorImage)).first;
      mm.color = it->second.get();
    }
    mm.normal = load(f.normal, false);
    mm.roughness = load(f.roughness, false);
    mm.metallic = load(f.metallic, false);
    mm.hasColor = mm.color || (mm.packed && !m.baseColorTexture.empty());
    mm.hasNormal = mm.normal || (mm.packed && !m.normalTexture.empty());
    mm.hasRoughness = mm.roughness || (mm.packed && !m.roughnessTexture.empty());
    mm.hasMetallic = mm.metallic || (mm.packed && !m.metallicTexture.empty());
    maps_.push_back(std::move(mm));
  }
}

}  // namespace binsynth
