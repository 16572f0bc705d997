#include "config/light_config.h"

#include <cmath>
#include <filesystem>

#include "config/pose_config.h"

namespace binsynth {
namespace fs = std::filesystem;

Vec3f blackbodyRgb(double kelvin) {
  // Planck spectrum integrated against CIE 1931 colour matching functions (Wyman et al. 2013
  // multi-lobe fit), then XYZ -> linear sRGB.
  auto g = [](double x, double mu, double s1, double s2) {
    const double t = (x - mu) / (x < mu ? s1 : s2);
    return std::exp(-0.5 * t * t);
  };
  double X = 0, Y = 0, Z = 0;
  for (double nm = 380; nm <= 780; nm += 5) {
    const double lambda = nm * 1e-9;
    const double planck = 1.0 / (std::pow(lambda, 5) * (std::exp(1.4387769e-2 / (lambda * kelvin)) - 1.0));
    const double xb = 1.056 * g(nm, 599.8, 37.9, 31.0) + 0.362 * g(nm, 442.0, 16.0, 26.7) - 0.065 * g(nm, 501.1, 20.4, 26.2);
    const double yb = 0.821 * g(nm, 568.8, 46.9, 40.5) + 0.286 * g(nm, 530.9, 16.3, 31.1);
    const double zb = 1.217 * g(nm, 437.0, 11.8, 36.0) + 0.681 * g(nm, 459.0, 26.0, 13.8);
    X += planck * xb;
    Y += planck * yb;
    Z += planck * zb;
  }
  Vec3d rgb(3.2406 * X - 1.5372 * Y - 0.4986 * Z, -0.9689 * X + 1.8758 * Y + 0.0415 * Z, 0.0557 * X - 0.2040 * Y + 1.0570 * Z);
  rgb = rgb.cwiseMax(0.0);
  return (rgb / rgb.maxCoeff()).cast<float>();
}

static double nonNegative(const YamlNode& n) {
  const double v = n.asDouble();
  if (v < 0) n.fail("must be >= 0 (got " + std::to_string(v) + ")");
  return v;
}

static Vec3d unitVector(const YamlNode& n) {
  const Vec3d v = parseVec3(n);
  if (v.norm() < 1e-9) n.fail("direction has zero length");
  return v.normalized();
}

Light parseLight(const YamlNode& node) {
  node.expectMap();
  const std::string type = node["type"].asString();
  Light l;
  auto common = [&](std::initializer_list<const char*> extra) {
    std::vector<std::string> keys = {"type", "color", "temperature_k", "intensity"};
    keys.insert(keys.end(), extra.begin(), extra.end());
    node.allowOnly(keys, " for a " + type + " light");
    if (node.has("color") && node.has("temperature_k")) node.fail("give either color or temperature_k");
    if (auto c = node.optional("color")) {
      const Vec3d v = parseVec3(*c);
      if ((v.array() < 0).any()) c->fail("colour components must be >= 0");
      l.color = v.cast<float>();
    }
    if (auto t = node.optional("temperature_k")) {
      const double k = t->asDouble();
      if (k < 1000 || k > 40000) t->fail("colour temperature must be in [1000, 40000] K");
      l.color = blackbodyRgb(k);
    }
    if (auto i = node.optional("intensity")) l.intensity = nonNegative(*i);
  };
  auto aimed = [&]() {
    if (node.has("direction") == node.has("target")) node.fail("give exactly one of 'direction' or 'target'");
    if (auto d = node.optional("direction")) l.direction = unitVector(*d);
    if (auto t = node.optional("target")) {
      const Vec3d d = parseVec3(*t) - l.position;
      if (d.norm() < 1e-9) t->fail("target equals the light position");
      l.direction = d.normalized();
    }
  };
  if (type == "point") {
    l.type = LightType::Point;
    common({"position"});
    l.position = parseVec3(node["position"]);
  } else if (type == "spot") {
    l.type = LightType::Spot;
    common({"position", "direction", "target", "cone_deg", "falloff_deg"});
    l.position = parseVec3(node["position"]);
    aimed();
    if (auto c = node.optional("cone_deg")) {
      l.spotAngleDeg = c->asDouble();
      if (!(l.spotAngleDeg > 0 && l.spotAngleDeg <= 90)) c->fail("cone half angle must be in (0, 90] degrees");
    }
    if (auto f = node.optional("falloff_deg")) {
      l.spotFalloffDeg = nonNegative(*f);
      if (l.spotFalloffDeg > l.spotAngleDeg) f->fail("falloff cannot exceed the cone angle");
    }
  } else if (type == "rect" || type == "area") {
    l.type = LightType::Rect;
    common({"position", "direction", "target", "size", "up"});
    l.position = parseVec3(node["position"]);
    aimed();
    const auto sz = node["size"].asDoubles(2);
    if (!(sz[0] > 0 && sz[1] > 0)) node["size"].fail("rect size must be > 0");
    l.size = {sz[0], sz[1]};
    Vec3d up = node.has("up") ? unitVector(node["up"]) : Vec3d(0, 1, 0);
    if (std::abs(up.dot(l.direction)) > 0.999) up = Vec3d(1, 0, 0);
    l.uAxis = up.cross(l.direction).normalized();
    l.vAxis = l.direction.cross(l.uAxis);
  } else if (type == "sphere") {
    l.type = LightType::Sphere;
    common({"position", "radius"});
    l.position = parseVec3(node["position"]);
    l.radius = node["radius"].asDouble();
    if (!(l.radius > 0)) node["radius"].fail("sphere radius must be > 0");
  } else if (type == "environment") {
    l.type = LightType::Environment;
    common({"map", "rotation_deg"});
    if (auto m = node.optional("map")) {
      const fs::path p = (fs::path(node.file()).parent_path() / m->asString()).lexically_normal();
      if (!fs::is_regular_file(p)) m->fail("environment map not found: " + p.string());
      l.envMap = p.string();
    }
    l.envRotationDeg = node.getDouble("rotation_deg", 0.0);
  } else {
    node["type"].fail("unknown light type '" + type + "' (point, spot, rect, sphere, environment)");
  }
  return l;
}

}  // namespace binsynth
