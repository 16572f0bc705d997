#include "config/dataset_config.h"

#include <filesystem>

#include "config/camera_config.h"
#include "config/render_config.h"

namespace binsynth {
namespace fs = std::filesystem;

bool intrinsicsPreset(const std::string& name, PinholeIntrinsics& k) {
  // Nominal values of common sensors (datasheet-level, not a calibration of any one unit).
  if (name == "azure_kinect_720p") k = {1280, 720, 607.0, 607.0, 639.5, 365.5};
  else if (name == "azure_kinect_720p_half") k = {640, 360, 303.5, 303.5, 319.5, 182.5};
  else if (name == "realsense_d435_640x480") k = {640, 480, 615.0, 615.0, 319.5, 239.5};
  else if (name == "linemod_640x480") k = {640, 480, 572.4114, 573.57043, 325.2611, 242.04899};
  else return false;
  return true;
}

static std::pair<double, double> range(const YamlNode& n, double lo, double hi) {
  const auto v = n.asDoubles(2);
  if (v[0] > v[1]) n.fail("range [min, max] has min > max");
  if (v[0] < lo || v[1] > hi) n.fail("range must lie within [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return {v[0], v[1]};
}

DatasetConfig parseDatasetConfig(const std::string& file) {
  const YamlNode root = YamlNode::loadFile(file);
  root.allowOnly({"seed", "scenes", "views", "name", "part", "count", "bin", "floor_material", "drop", "simulation", "decomposition", "camera",
                  "lights", "materials", "render", "output"});
  DatasetConfig c;
  c.seed = static_cast<uint64_t>(root.getInt("seed", 1));
  if (auto v = root.optional("scenes")) {
    c.scenes = static_cast<int>(v->asInt());
    if (c.scenes < 1 || c.scenes > 1000000) v->fail("scenes must be in [1, 1e6]");
  }
  if (auto v = root.optional("views")) {
    c.views = static_cast<int>(v->asInt());
    if (c.views < 1 || c.views > 1000) v->fail("views must be in [1, 1000] (one scene folder holds at most 1000 images)");
  }
  c.name = root.getString("name", c.name);
  c.part = parsePartConfig(root["part"]);
  c.count = parseCountRange(root["count"]);
  c.bin = parseBinSpec(root["bin"], &c.binMaterial);
  c.floorMaterial = root.getString("floor_material", c.floorMaterial);
  auto drop = root.optional("drop");
  auto sim = root.optional("simulation");
  parseDropSettings(drop ? &*drop : nullptr, sim ? &*sim : nullptr, c.drop);
  auto dec = root.optional("decomposition");
  c.decomposition = parseDecomposition(dec ? &*dec : nullptr);
  if (auto cam = root.optional("camera")) {
    cam->allowOnly({"preset", "resolution", "intrinsics", "cap_angle_deg", "height_mm", "look_jitter_mm", "roll_max_deg"}, " for camera");
    if (auto p = cam->optional("preset")) {
      if (!intrinsicsPreset(p->asString(), c.intrinsics))
        p->fail("unknown camera preset '" + p->asString() + "' (azure_kinect_720p, azure_kinect_720p_half, realsense_d435_640x480, linemod_640x480)");
      if (cam->has("intrinsics")) cam->fail("give either preset or resolution + intrinsics");
    } else if (cam->has("intrinsics") || cam->has("resolution")) {
      c.intrinsics = parseIntrinsics(*cam);
    }
    if (auto v = cam->optional("cap_angle_deg")) {
      c.capAngleDeg = v->asDouble();
      if (!(c.capAngleDeg >= 0 && c.capAngleDeg < 80)) v->fail("cap_angle_deg must be in [0, 80)");
    }
    if (auto v = cam->optional("height_mm")) std::tie(c.heightMin, c.heightMax) = range(*v, 1, 1e5);
    if (auto v = cam->optional("look_jitter_mm")) c.lookJitter = v->asDouble();
    if (auto v = cam->optional("roll_max_deg")) c.rollMaxDeg = v->asDouble();
  }
  if (auto l = root.optional("lights")) {
    l->allowOnly({"count", "intensity", "temperature_k", "height_mm", "spread_mm", "size_mm", "environment"}, " for lights");
    if (auto v = l->optional("count")) {
      c.lightCount = parseCountRange(*v);
      if (c.lightCount.second > 16) v->fail("at most 16 lights");
    }
    if (auto v = l->optional("intensity")) std::tie(c.lightIntensityMin, c.lightIntensityMax) = range(*v, 0, 1e6);
    if (auto v = l->optional("temperature_k")) std::tie(c.temperatureMin, c.temperatureMax) = range(*v, 1000, 40000);
    if (auto v = l->optional("height_mm")) std::tie(c.lightHeightMin, c.lightHeightMax) = range(*v, 1, 1e5);
    if (auto v = l->optional("spread_mm")) c.lightSpread = v->asDouble();
    if (auto v = l->optional("size_mm")) c.lightSize = v->asDouble();
    if (auto v = l->optional("environment")) std::tie(c.envMin, c.envMax) = range(*v, 0, 1e6);
  }
  if (auto m = root.optional("materials")) {
    m->allowOnly({"albedo_jitter", "roughness_jitter"}, " for materials");
    c.albedoJitter = m->getDouble("albedo_jitter", c.albedoJitter);
    c.roughnessJitter = m->getDouble("roughness_jitter", c.roughnessJitter);
  }
  c.render.spp = 64;
  c.render.maxBounces = 4;
  if (auto r = root.optional("render")) c.render = parseRenderSettings(*r, c.render);
  if (auto o = root.optional("output")) {
    o->allowOnly({"rgb_format", "jpeg_quality", "depth_scale"}, " for output");
    c.rgbFormat = o->getString("rgb_format", c.rgbFormat);
    if (c.rgbFormat != "jpg" && c.rgbFormat != "png") (*o)["rgb_format"].fail("rgb_format must be jpg (BOP PBR splits) or png");
    c.jpegQuality = static_cast<int>(o->getInt("jpeg_quality", c.jpegQuality));
    c.depthScale = o->getDouble("depth_scale", c.depthScale);
    if (!(c.depthScale > 0)) (*o)["depth_scale"].fail("must be > 0");
  }
  return c;
}

}  // namespace binsynth
