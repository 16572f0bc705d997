#include "render/env_map.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "image/image_io.h"
#include "render/sampling.h"

namespace binsynth {

EnvironmentMap::EnvironmentMap(const std::string& file, double rotationDeg) : rotation_(rotationDeg * kPi / 180) {
  img_ = readImageFloat(file);
  if (img_.width < 2 || img_.height < 1) throw InputError(file + ": environment map is empty");
  if (img_.channels < 3) {
    ImageF rgb(img_.width, img_.height, 3);
    for (int y = 0; y < img_.height; ++y)
      for (int x = 0; x < img_.width; ++x)
        for (int c = 0; c < 3; ++c) rgb.at(x, y, c) = img_.at(x, y, 0);
    img_ = std::move(rgb);
  }
  for (float v : img_.pixels)
    if (!std::isfinite(v) || v < 0) throw InputError(file + ": environment map has negative or non-finite values");
  build();
}

EnvironmentMap::EnvironmentMap(ImageF image, double rotationDeg) : img_(std::move(image)), rotation_(rotationDeg * kPi / 180) { build(); }

void EnvironmentMap::build() {
  const int W = img_.width, H = img_.height;
  conditional_.assign(H, std::vector<double>(W + 1, 0.0));
  marginal_.assign(H + 1, 0.0);
  rowWeight_.assign(H, 0.0);
  double solidAngleWeight = 0, upward = 0;
  for (int y = 0; y < H; ++y) {
    const double theta = kPi * (y + 0.5) / H, sinTheta = std::sin(theta), cosTheta = std::cos(theta);
    solidAngleWeight += W * sinTheta;
    for (int x = 0; x < W; ++x) {
      const Vec3d c(img_.at(x, y, 0), img_.at(x, y, 1), img_.at(x, y, 2));
      conditional_[y][x + 1] = conditional_[y][x] + luminance(c) * sinTheta + 1e-12;
      if (cosTheta > 0) upward += luminance(c) * sinTheta * cosTheta;
    }
    rowWeight_[y] = conditional_[y][W];
    marginal_[y + 1] = marginal_[y] + rowWeight_[y];
  }
  total_ = marginal_[H];
  averageLuminance_ = solidAngleWeight > 0 ? total_ / solidAngleWeight : 0;
  upwardIrradiance_ = upward * (kPi / H) * (2 * kPi / W);  // texel solid angle = sin(theta) dtheta dphi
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
  const int x = std::min(img_.width - 1, static_cast<int>(uv.x() * img_.width));
  const int y = std::min(img_.height - 1, static_cast<int>(uv.y() * img_.height));
  return {img_.at(x, y, 0), img_.at(x, y, 1), img_.at(x, y, 2)};
}

static int findInterval(const std::vector<double>& cdf, double value) {
  const auto it = std::upper_bound(cdf.begin(), cdf.end(), value);
  return std::clamp(static_cast<int>(it - cdf.begin()) - 1, 0, static_cast<int>(cdf.size()) - 2);
}

Vec3d EnvironmentMap::sample(const Vec2d& u, double& pdf) const {
  const int W = img_.width, H = img_.height;
  const int y = findInterval(marginal_, u.y() * total_);
  const double ry = (u.y() * total_ - marginal_[y]) / std::max(1e-300, rowWeight_[y]);
  const int x = findInterval(conditional_[y], u.x() * rowWeight_[y]);
  const double rx = (u.x() * rowWeight_[y] - conditional_[y][x]) / std::max(1e-300, conditional_[y][x + 1] - conditional_[y][x]);
  const double uu = (x + std::clamp(rx, 0.0, 1.0)) / W, vv = (y + std::clamp(ry, 0.0, 1.0)) / H;
  const Vec3d d = fromUv(uu, vv);
  pdf = this->pdf(d);
  return d;
}

double EnvironmentMap::pdf(const Vec3d& d) const {
  const int W = img_.width, H = img_.height;
  const Vec2d uv = toUv(d);
  const int x = std::min(W - 1, static_cast<int>(uv.x() * W)), y = std::min(H - 1, static_cast<int>(uv.y() * H));
  const double sinTheta = std::sqrt(std::max(0.0, 1 - d.z() * d.z()));
  if (sinTheta <= 1e-9 || total_ <= 0) return 0;
  const double p = (conditional_[y][x + 1] - conditional_[y][x]) / total_;  // probability of the texel
  return p * W * H / (2 * kPi * kPi * sinTheta);
}

}  // namespace binsynth
