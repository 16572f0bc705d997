#include "render/light_set.h"

#include <cmath>
#include <limits>

#include "render/sampling.h"
#include "render/spherical_rect.h"

namespace binsynth {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

double spotFalloff(const Light& l, const Vec3d& fromLight) {
  const double c = fromLight.dot(l.direction);
  const double cosOuter = std::cos(l.spotAngleDeg * kPi / 180), cosInner = std::cos((l.spotAngleDeg - l.spotFalloffDeg) * kPi / 180);
  if (c <= cosOuter) return 0;
  if (c >= cosInner) return 1;
  const double t = (c - cosOuter) / (cosInner - cosOuter);
  return t * t * (3 - 2 * t);
}

bool raySphere(const Vec3d& o, const Vec3d& d, const Vec3d& c, double r, double& t) {
  const Vec3d oc = o - c;
  const double b = oc.dot(d), cc = oc.squaredNorm() - r * r, disc = b * b - cc;
  if (disc < 0) return false;
  const double s = std::sqrt(disc);
  t = -b - s;
  if (t <= 0) t = -b + s;
  return t > 0;
}
}  // namespace

LightSet::LightSet(const std::vector<Light>& lights, const Vec3d& sceneCenter, LightSelection selection) : lights_(lights) {
  for (size_t i = 0; i < lights_.size(); ++i) {
    const Light& l = lights_[i];
    emission_.push_back(l.color.cast<double>() * l.intensity);
    const Vec3d ex = l.size.x() * l.uAxis, ey = l.size.y() * l.vAxis;
    rects_.push_back(l.type == LightType::Rect ? RectFrame(l.position - 0.5 * ex - 0.5 * ey, ex, ey) : RectFrame());
    if (lights_[i].type == LightType::Environment) {
      envIndex_ = static_cast<int>(i);  // the last one counts; the config allows one
      envMap_.reset();
      if (!lights_[i].envMap.empty()) envMap_ = std::make_unique<EnvironmentMap>(lights_[i].envMap, lights_[i].envRotationDeg);
    }
  }
  // Estimated irradiance (luminance) on an upward-facing surface at the scene centre; lengths in
  // metres, as the point lights' falloff. A light below the centre keeps a small share.
  const size_t n = lights_.size();
  std::vector<double> power(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const Light& l = lights_[i];
    const double lum = luminance(emission_[i]);
    const Vec3d toLight = (l.position - sceneCenter) * 1e-3;
    const double d2 = std::max(1e-8, toLight.squaredNorm()), cosUp = std::max(0.05, toLight.z() / std::sqrt(d2));
    switch (l.type) {
      case LightType::Point: power[i] = lum * cosUp / d2; break;
      case LightType::Spot: power[i] = lum * spotFalloff(l, -toLight / std::sqrt(d2)) * cosUp / d2; break;
      case LightType::Rect: {
        const double cosLight = std::max(0.0, -l.direction.dot(toLight) / std::sqrt(d2));
        power[i] = lum * std::min(2 * kPi, l.size.x() * l.size.y() * 1e-6 * cosLight / d2) * cosUp;
        break;
      }
      case LightType::Sphere: power[i] = lum * std::min(2 * kPi, kPi * l.radius * l.radius * 1e-6 / d2) * cosUp; break;
      case LightType::Environment:
        power[i] = envMap_ && static_cast<int>(i) == envIndex_ ? envMap_->upwardIrradiance() * l.intensity : kPi * lum;
        break;
    }
    if (!(power[i] >= 0) || !std::isfinite(power[i])) power[i] = 0;
  }
  std::vector<bool> in(n, true);
  if (hasConstantSky()) in[envIndex_] = false;  // not light-sampled
  double total = 0;
  int count = 0;
  for (size_t i = 0; i < n; ++i)
    if (in[i]) total += power[i], ++count;
  pick_.assign(n, 0.0);
  pickCdf_.assign(n + 1, 0.0);
  for (size_t i = 0; i < n; ++i) {
    if (in[i]) pick_[i] = selection == LightSelection::Power && total > 0 ? 0.9 * power[i] / total + 0.1 / count : 1.0 / count;
    pickCdf_[i + 1] = pickCdf_[i] + pick_[i];
  }
}

LightSample LightSet::sample(const Vec3d& x, const Vec2d& uPickAndPlace) const {
  LightSample s;
  const int count = static_cast<int>(lights_.size());
  if (count == 0 || pickCdf_[count] <= 0) return s;  // no light to sample (only a constant sky)
  const double uPick = uPickAndPlace.x() * pickCdf_[count];
  int i = 0;
  while (i < count - 1 && (uPick >= pickCdf_[i + 1] || pickCdf_[i + 1] == pickCdf_[i])) ++i;  // a handful of lights: linear search
  const double pick = pick_[i];
  if (pick <= 0) return s;
  const Vec2d u(remapWithin(uPick, pickCdf_[i], pick), uPickAndPlace.y());
  const Light& l = lights_[i];
  s.light = i;
  switch (l.type) {
    case LightType::Point:
    case LightType::Spot: {
      const Vec3d toL = l.position - x;
      s.dist = toL.norm();
      s.wi = toL * (1.0 / s.dist);
      const double rm = s.dist * 1e-3;
      double fall = 1.0;
      if (l.type == LightType::Spot) fall = spotFalloff(l, -s.wi);
      s.Li = emission_[i] * (fall / (rm * rm));
      s.pdf = pick;
      s.delta = true;
      break;
    }
    case LightType::Rect: {
      if ((x - l.position).dot(l.direction) <= 0) return LightSample{};  // behind the emitting side
      const SphericalRect sr(x, rects_[i]);
      const Vec3d p = sr.solidAngle() > 0 ? sr.sample(u)
                                          : Vec3d(l.position + (u.x() - 0.5) * l.size.x() * l.uAxis + (u.y() - 0.5) * l.size.y() * l.vAxis);
      const Vec3d toL = p - x;
      s.dist = toL.norm();
      s.wi = toL * (1.0 / s.dist);
      const double cosL = -s.wi.dot(l.direction);
      if (cosL <= 0 || !(s.dist > 0)) return LightSample{};
      s.Li = emission_[i];
      s.pdf = sr.solidAngle() > 0 ? pick / sr.solidAngle() : pick * s.dist * s.dist / (l.size.x() * l.size.y() * cosL);
      break;
    }
    case LightType::Sphere: {
      const Vec3d toC = l.position - x;
      const double d2 = toC.squaredNorm();
      if (d2 <= l.radius * l.radius) return LightSample{};
      const double cosMax = std::sqrt(std::max(0.0, 1 - l.radius * l.radius / d2));
      const Frame f(toC.normalized());
      s.wi = f.toWorld(sampleUniformCone(u, cosMax));
      double t;
      if (!raySphere(x, s.wi, l.position, l.radius, t)) t = std::sqrt(d2) - l.radius;  // grazing: rounding
      s.dist = t;
      s.Li = emission_[i];
      s.pdf = pick / (2 * kPi * (1 - cosMax));
      break;
    }
    case LightType::Environment: {
      double p;
      if (!envMap_) return LightSample{};  // a constant sky is never picked (pick 0)
      s.wi = envMap_->sample(u, p);
      s.Li = envMap_->radiance(s.wi) * l.intensity;
      s.dist = kInf;
      s.pdf = pick * p;
      break;
    }
  }
  return s;
}

bool LightSet::intersect(const Vec3d& o, const Vec3d& d, double tmax, LightHit& hit, int skip) const {
  bool found = false;
  for (size_t i = 0; i < lights_.size(); ++i) {
    if (static_cast<int>(i) == skip) continue;
    const Light& l = lights_[i];
    double t = kInf;
    if (l.type == LightType::Rect) {
      const double denom = d.dot(l.direction);
      if (denom >= 0) continue;  // seen from behind: rect lights emit on one side and are invisible from the back
      t = (l.position - o).dot(l.direction) / denom;
      if (t <= 0) continue;
      const Vec3d p = o + t * d - l.position;
      if (std::abs(p.dot(l.uAxis)) > 0.5 * l.size.x() || std::abs(p.dot(l.vAxis)) > 0.5 * l.size.y()) continue;
    } else if (l.type == LightType::Sphere) {
      if (!raySphere(o, d, l.position, l.radius, t)) continue;
    } else {
      continue;
    }
    if (t < tmax && (!found || t < hit.t)) {
      found = true;
      hit.t = t;
      hit.Le = emission_[i];
      hit.light = static_cast<int>(i);
    }
  }
  return found;
}

double LightSet::pdf(int index, const Vec3d& x, const Vec3d& d, double t) const {
  const Light& l = lights_[index];
  const double pick = pick_[index];
  if (l.type == LightType::Rect) {
    const double cosL = -d.dot(l.direction);
    if (cosL <= 0) return 0;
    const SphericalRect sr(x, rects_[index]);
    return sr.solidAngle() > 0 ? pick / sr.solidAngle() : pick * t * t / (l.size.x() * l.size.y() * cosL);
  }
  if (l.type == LightType::Sphere) {
    const double d2 = (l.position - x).squaredNorm();
    const double cosMax = std::sqrt(std::max(0.0, 1 - l.radius * l.radius / d2));
    return pick / (2 * kPi * (1 - cosMax));
  }
  return 0;
}

Vec3d LightSet::environment(const Vec3d& d) const {
  if (envIndex_ < 0) return Vec3d::Zero();
  return envMap_ ? Vec3d(envMap_->radiance(d) * lights_[envIndex_].intensity) : emission_[envIndex_];
}

double LightSet::environmentPdf(const Vec3d& d) const {
  if (envIndex_ < 0 || !envMap_) return 0;  // a constant sky is not light-sampled where paths continue
  return pick_[envIndex_] * envMap_->pdf(d);
}

}  // namespace binsynth
