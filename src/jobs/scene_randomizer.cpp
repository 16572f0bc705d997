#include "jobs/scene_randomizer.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "assets/procedural_texture.h"
#include "config/light_config.h"
#include "core/hsv.h"

namespace binsynth {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

std::vector<int> drawPartCounts(Rng& rng, const DatasetConfig& c) {
  std::vector<int> n(c.parts.size(), 0);
  const int shared = c.anySharedCount() ? static_cast<int>(rng.uniformInt(c.count.first, c.count.second)) : 0;
  // sample: k of the types take part in this scene (a partial Fisher-Yates shuffle).
  std::vector<bool> used(c.parts.size(), true);
  if (c.sampleTypes > 0 && c.sampleTypes < static_cast<int>(c.parts.size())) {
    std::vector<size_t> order(c.parts.size());
    for (size_t t = 0; t < order.size(); ++t) order[t] = t;
    for (int i = 0; i < c.sampleTypes; ++i) std::swap(order[i], order[i + rng.uniformInt(0, static_cast<int64_t>(order.size()) - 1 - i)]);
    used.assign(c.parts.size(), false);
    for (int i = 0; i < c.sampleTypes; ++i) used[order[i]] = true;
  }
  std::vector<size_t> sharing;
  double total = 0;
  for (size_t t = 0; t < c.parts.size(); ++t) {
    if (!used[t]) continue;
    if (c.parts[t].count) n[t] = static_cast<int>(rng.uniformInt(c.parts[t].count->first, c.parts[t].count->second));
    else sharing.push_back(t), total += c.parts[t].weight;
  }
  if (sharing.empty()) return n;
  if (sharing.size() == 1) {
    n[sharing[0]] = shared;
    return n;
  }
  for (int i = 0; i < shared; ++i) {
    double u = rng.uniform() * total;
    size_t pick = sharing.back();
    for (size_t t : sharing) {
      if (u < c.parts[t].weight) {
        pick = t;
        break;
      }
      u -= c.parts[t].weight;
    }
    ++n[pick];
  }
  return n;
}

Rigid3d sampleCamera(Rng& rng, const DatasetConfig& c) {
  const double cosMax = std::cos(c.camera.capAngleDeg * kPi / 180);
  const double cosT = 1 - rng.uniform() * (1 - cosMax), sinT = std::sqrt(std::max(0.0, 1 - cosT * cosT));
  const double phi = rng.uniform(c.camera.azimuthMin, c.camera.azimuthMax), h = rng.uniform(c.camera.heightMin, c.camera.heightMax);
  const Vec3d eye(h * sinT / cosT * std::cos(phi), h * sinT / cosT * std::sin(phi), h);
  const double jr = c.camera.lookJitter * std::sqrt(rng.uniform()), ja = rng.uniform(0, 2 * kPi);
  const Vec3d target(jr * std::cos(ja), jr * std::sin(ja), 0);
  const double roll = rng.uniform(-c.camera.rollMaxDeg, c.camera.rollMaxDeg) * kPi / 180;
  const Vec3d up(std::cos(roll), std::sin(roll), 0);
  const Vec3d dir = (target - eye).normalized();
  const Vec3d upPerp = (up - dir * dir.dot(up)).norm() > 1e-6 ? up : Vec3d(0, 1, 0);
  return worldFromCamLookAt(eye, target, upPerp);
}

std::vector<Light> sampleLights(Rng& rng, const DatasetConfig& c) {
  std::vector<Light> lights;
  const int n = static_cast<int>(rng.uniformInt(c.lights.count.first, c.lights.count.second));
  for (int i = 0; i < n; ++i) {
    Light l;
    l.type = LightType::Rect;
    l.position = Vec3d(rng.uniform(-c.lights.spread, c.lights.spread), rng.uniform(-c.lights.spread, c.lights.spread),
                       rng.uniform(c.lights.heightMin, c.lights.heightMax));
    l.direction = (Vec3d::Zero() - l.position).normalized();
    l.size = Vec2d(c.lights.size, c.lights.size);
    Vec3d up(0, 1, 0);
    if (std::abs(up.dot(l.direction)) > 0.999) up = Vec3d(1, 0, 0);
    l.uAxis = up.cross(l.direction).normalized();
    l.vAxis = l.direction.cross(l.uAxis);
    l.intensity = rng.uniform(c.lights.intensityMin, c.lights.intensityMax);
    l.color = blackbodyRgb(rng.uniform(c.lights.temperatureMin, c.lights.temperatureMax));
    lights.push_back(l);
  }
  Light env;
  env.type = LightType::Environment;
  env.intensity = rng.uniform(c.lights.envMin, c.lights.envMax);
  lights.push_back(env);
  return lights;
}

Material jitterMaterial(Rng& rng, const Material& base, double albedo, double roughness) {
  Material m = base;
  const double a = rng.uniform(-albedo, albedo);
  // A vertex-coloured part's base colour multiplies its colours: jittered as a factor 1 + a
  // (the product is clamped to 1 where it is shaded), so that brightening is not clipped away.
  for (int k = 0; k < 3; ++k)
    m.baseColor[k] = static_cast<float>(base.vertexColors ? std::max(0.0, base.baseColor[k] * (1 + a)) : std::clamp(base.baseColor[k] + a, 0.0, 1.0));
  m.roughness = static_cast<float>(std::clamp(base.roughness + rng.uniform(-roughness, roughness), 0.02, 1.0));
  return m;
}

Material drawTextureSet(Rng& rng, const Material& base, const std::vector<TextureSet>& sets, std::pair<double, double> tileMm) {
  const TextureSet& set = sets.at(static_cast<size_t>(rng.uniformInt(0, static_cast<int64_t>(sets.size()) - 1)));
  const double tile = rng.uniform(tileMm.first, tileMm.second);
  return applyTextureSet(base, set, tile, rng.uniform(0, 360));
}

void drawEnvironmentMap(Rng& rng, const DatasetConfig& c, std::vector<Light>& lights) {
  if (c.lights.environmentMaps.empty()) return;
  const std::string& map = c.lights.environmentMaps.at(static_cast<size_t>(rng.uniformInt(0, static_cast<int64_t>(c.lights.environmentMaps.size()) - 1)));
  const double turn = rng.uniform(0, 360);
  for (Light& l : lights)
    if (l.type == LightType::Environment) l.envMap = map, l.envRotationDeg = turn, l.color = Vec3f::Ones();
}

Material drawBinMaterial(Rng& rng, const std::vector<Material>& presets, double hueJitterDeg, double valueJitter) {
  Material m = presets.at(static_cast<size_t>(rng.uniformInt(0, static_cast<int64_t>(presets.size()) - 1)));
  if (hueJitterDeg > 0 || valueJitter > 0) {
    Vec3d hsv = rgbToHsv(m.baseColor.cast<double>());
    hsv.x() += rng.uniform(-hueJitterDeg, hueJitterDeg);
    hsv.z() = std::clamp(hsv.z() * (1 + rng.uniform(-valueJitter, valueJitter)), 0.0, 1.0);
    m.baseColor = hsvToRgb(hsv).cast<float>();
  }
  return m;
}

Material drawFloorMaterial(Rng& rng, const Material& base, const DatasetConfig& c, const Vec2d& planeSize) {
  Material m = base;
  if (c.floor.textures == FloorConfig::Textures::None) return m;
  const double tile = rng.uniform(c.floor.tileMm.first, c.floor.tileMm.second);
  m.uvScale = Vec2f(static_cast<float>(planeSize.x() / tile), static_cast<float>(planeSize.y() / tile));
  m.baseColor = Vec3f::Ones();  // the texture is the colour
  if (c.floor.textures == FloorConfig::Textures::Sets) {
    const TextureSet& set = c.floor.sets.at(static_cast<size_t>(rng.uniformInt(0, static_cast<int64_t>(c.floor.sets.size()) - 1)));
    return applyTextureSet(base, set, tile, rng.uniform(0, 360));
  }
  if (c.floor.textures == FloorConfig::Textures::Folder) {
    m.baseColorTexture = c.floor.textureFiles.at(static_cast<size_t>(rng.uniformInt(0, static_cast<int64_t>(c.floor.textureFiles.size()) - 1)));
  } else {
    m.baseColorImage = std::make_shared<const ImageF>(randomProceduralTexture(rng));
  }
  return m;
}

}  // namespace binsynth
