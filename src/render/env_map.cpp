#include "render/env_map.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/shared_cache.h"
#include "image/image_io.h"
#include "render/sampling.h"

namespace binsynth {

namespace {

ImageF readEnvironmentImage(const std::string& file) {
  ImageF img = readImageFloat(file);
  if (img.width < 2 || img.height < 1) throw InputError(file + ": environment map is empty");
  if (img.channels < 3) {
    ImageF rgb(img.width, img.height, 3);
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        for (int c = 0; c < 3; ++c) rgb.at(x, y, c) = img.at(x, y, 0);
    img = std::move(rgb);
  }
  for (float v : img.pixels)
    if (!std::isfinite(v) || v < 0) throw InputError(file + ": environment map has negative or non-finite values");
  return img;
}

}  // namespace

size_t EnvironmentMap::Data::bytes() const {
  return img.pixels.size() * sizeof(float) + (marginal.size() + rowWeight.size() + conditional.size() * (img.width + 1)) * sizeof(double);
}

EnvironmentMap::EnvironmentMap(const std::string& file, double rotationDeg) : rotation_(rotationDeg * kPi / 180) {
  static SharedCache<Data> cache(kEnvironmentCacheBytes);
  d_ = cache.get(file, [&] { return build(readEnvironmentImage(file)); });
}

EnvironmentMap::EnvironmentMap(ImageF image, double rotationDeg) : d_(build(std::move(image))), rotation_(rotationDeg * kPi / 180) {}

std::shared_ptr<const EnvironmentMap::Data> EnvironmentMap::build(ImageF image) {
  auto out = std::make_shared<Data>();
  Data& D = *out;
  D.img = std::move(image);
  const int W = D.img.width, H = D.img.height;
  D.conditional.assign(H, std::vector<double>(W + 1, 0.0));
  D.marginal.assign(H + 1, 0.0);
  D.rowWeight.assign(H, 0.0);
  double solidAngleWeight = 0, upward = 0;
  for (int y = 0; y < H; ++y) {
    const double theta = kPi * (y + 0.5) / H, sinTheta = std::sin(theta), cosTheta = std::cos(theta);
    solidAngleWeight += W * sinTheta;
    for (int x = 0; x < W; ++x) {
      const Vec3d c(D.img.at(x, y, 0), D.img.at(x, y, 1), D.img.at(x, y, 2));
      D.conditional[y][x + 1] = D.conditional[y][x] + luminance(c) * sinTheta + 1e-12;
      if (cosTheta > 0) upward += luminance(c) * sinTheta * cosTheta;
    }
    D.rowWeight[y] = D.conditional[y][W];
    D.marginal[y + 1] = D.marginal[y] + D.rowWeight[y];
  }
  D.total = D.marginal[H];
  D.averageLuminance = solidAngleWeight > 0 ? D.total / solidAngleWeight : 0;
  D.upwardIrradiance = upward * (kPi / H) * (2 * kPi / W);  // texel solid angle = sin(theta) dtheta dphi
  return out;
}

Vec2d EnvironmentMap::toUv(const Vec3d& d) const {
  double phi = std::atan2(d.y(), d.x()) - rotation_;
  phi = phi - 2 * kPi * std::floor(phi / (2 * kPi));
  const double theta = std::acos(std::clamp(d.z(), -1.0, 1.0));
  return {phi / (2 * kPi), theta / kPi};
}

Vec3d EnvironmentMap::fromUv(double u, double v) const {
  const double phi = 2 * kPi * u + rotation_, theta = kPi * v;
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

Vec3d EnvironmentMap::radiance(const Vec3d& d) const {
  const Vec2d uv = toUv(d);
  const int x = std::min(d_->img.width - 1, static_cast<int>(uv.x() * d_->img.width));
  const int y = std::min(d_->img.height - 1, static_cast<int>(uv.y() * d_->img.height));
  return {d_->img.at(x, y, 0), d_->img.at(x, y, 1), d_->img.at(x, y, 2)};
}

static int findInterval(const std::vector<double>& cdf, double value) {
  const auto it = std::upper_bound(cdf.begin(), cdf.end(), value);
  return std::clamp(static_cast<int>(it - cdf.begin()) - 1, 0, static_cast<int>(cdf.size()) - 2);
}

Vec3d EnvironmentMap::sample(const Vec2d& u, double& pdf) const {
  const int W = d_->img.width, H = d_->img.height;
  const int y = findInterval(d_->marginal, u.y() * d_->total);
  const double ry = (u.y() * d_->total - d_->marginal[y]) / std::max(1e-300, d_->rowWeight[y]);
  const int x = findInterval(d_->conditional[y], u.x() * d_->rowWeight[y]);
  const double rx = (u.x() * d_->rowWeight[y] - d_->conditional[y][x]) / std::max(1e-300, d_->conditional[y][x + 1] - d_->conditional[y][x]);
  const double uu = (x + std::clamp(rx, 0.0, 1.0)) / W, vv = (y + std::clamp(ry, 0.0, 1.0)) / H;
  const Vec3d d = fromUv(uu, vv);
  pdf = this->pdf(d);
  return d;
}

double EnvironmentMap::pdf(const Vec3d& d) const {
  const int W = d_->img.width, H = d_->img.height;
  const Vec2d uv = toUv(d);
  const int x = std::min(W - 1, static_cast<int>(uv.x() * W)), y = std::min(H - 1, static_cast<int>(uv.y() * H));
  const double sinTheta = std::sqrt(std::max(0.0, 1 - d.z() * d.z()));
  if (sinTheta <= 1e-9 || d_->total <= 0) return 0;
  const double p = (d_->conditional[y][x + 1] - d_->conditional[y][x]) / d_->total;  // probability of the texel
  return p * W * H / (2 * kPi * kPi * sinTheta);
}

}  // namespace binsynth
