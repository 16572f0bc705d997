#include "config/rig_config.h"

#include <fmt/format.h>

#include "config/camera_config.h"
#include "config/pose_config.h"
#include "config/sensor_config.h"

namespace binsynth {

namespace {

bool validName(const std::string& n) {
  if (n.empty() || n.size() > 32) return false;
  for (char ch : n)
    if (!((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_')) return false;
  return true;
}

void parseModalities(const YamlNode& n, SensorSpec& s) {
  n.expectSequence();
  if (n.size() == 0) n.fail("modalities needs at least one of rgb, gray, depth");
  s.rgb = s.gray = s.depth = false;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string m = n.at(i).asString();
    bool* flag = m == "rgb" ? &s.rgb : m == "gray" ? &s.gray : m == "depth" ? &s.depth : nullptr;
    if (!flag) n.at(i).fail("unknown modality '" + m + "' (rgb, gray, depth; polarisation (aolp, dolp) is not supported yet)");
    if (*flag) n.at(i).fail("modality '" + m + "' is listed twice");
    *flag = true;
  }
}

void parseFormats(const YamlNode& n, SensorSpec& s) {
  n.allowOnly({"rgb", "gray", "depth", "gray_bits"}, " for formats");
  if (auto v = n.optional("rgb")) {
    if (!s.rgb) v->fail("an rgb format for a sensor without the rgb modality");
    s.rgbFormat = v->asString();
    if (s.rgbFormat != "jpg" && s.rgbFormat != "png") v->fail("rgb is written as jpg or png (8-bit sRGB); '" + s.rgbFormat + "' cannot hold it");
  }
  if (auto v = n.optional("gray")) {
    if (!s.gray) v->fail("a gray format for a sensor without the gray modality");
    s.grayFormat = v->asString();
    if (s.grayFormat != "png" && s.grayFormat != "tif") v->fail("gray is written as png or tif (8 or 16-bit); '" + s.grayFormat + "' cannot hold it");
  }
  if (auto v = n.optional("gray_bits")) {
    if (!s.gray) v->fail("gray_bits for a sensor without the gray modality");
    s.grayBits = static_cast<int>(v->asIntIn(8, 16));
    if (s.grayBits != 8 && s.grayBits != 16) v->fail("gray_bits must be 8 or 16");
  }
  if (auto v = n.optional("depth")) {
    if (!s.depth) v->fail("a depth format for a sensor without the depth modality");
    s.depthFormat = v->asString();
    if (s.depthFormat != "png" && s.depthFormat != "tif")
      v->fail("depth is written as 16-bit png or tif (lossless); '" + s.depthFormat + "' cannot hold it");
  }
}

SensorSpec parseSensorEntry(const YamlNode& n, const SensorSpec& defaults) {
  n.allowOnly({"name", "preset", "resolution", "intrinsics", "fov_deg", "distortion", "modalities", "rig_from_sensor", "sensor", "formats",
               "depth_scale"},
              " for a rig sensor");
  SensorSpec s = defaults;
  const YamlNode nameNode = n["name"];
  s.name = nameNode.asString();
  if (!validName(s.name)) nameNode.fail("sensor name '" + s.name + "' must be 1-32 characters of [a-z0-9_] (it is part of BOP file names)");
  // scene_gt_info_{s}.json and scene_gt_coco_{s}.json must not read as another sensor's scene_gt file.
  if (s.name == "info" || s.name == "coco" || s.name.rfind("info_", 0) == 0 || s.name.rfind("coco_", 0) == 0)
    nameNode.fail("sensor name '" + s.name + "' would make scene_gt_" + s.name + ".json read as a BOP info or COCO file; pick another");
  if (auto p = n.optional("preset")) {
    if (n.has("intrinsics") || n.has("resolution") || n.has("fov_deg")) n.fail("give either preset or resolution + intrinsics (or fov_deg)");
    if (!intrinsicsPreset(p->asString(), s.intrinsics)) p->fail("unknown camera preset '" + p->asString() + "' (" + intrinsicsPresetNames() + ")");
  } else {
    s.intrinsics = parseIntrinsics(n);
  }
  if (auto d = n.optional("distortion")) s.intrinsics.distortion = parseDistortion(*d, s.intrinsics);
  s.rgb = true, s.gray = false, s.depth = true;
  if (auto m = n.optional("modalities")) parseModalities(*m, s);
  if (auto p = n.optional("rig_from_sensor")) s.rigFromSensor = parsePose(*p);
  if (auto m = n.optional("sensor")) s.model = parseSensor(*m);
  if (!s.depth) s.model.depth.enabled = false;
  if (!s.rgb && !s.gray) s.model.rgb.enabled = false;
  if (auto f = n.optional("formats")) parseFormats(*f, s);
  if (auto v = n.optional("depth_scale")) {
    if (!s.depth) v->fail("depth_scale for a sensor without the depth modality");
    s.depthScale = v->asDouble();
    if (!(s.depthScale > 0 && s.depthScale <= 100)) v->fail("depth_scale must be in (0, 100] mm per unit");
  }
  return s;
}

}  // namespace

std::vector<SensorSpec> parseRig(const YamlNode& rig, const SensorSpec& defaults) {
  rig.expectSequence();
  if (rig.size() == 0) rig.fail("a rig needs at least one sensor");
  if (rig.size() > 16) rig.fail("at most 16 sensors in a rig");
  std::vector<SensorSpec> out;
  for (size_t i = 0; i < rig.size(); ++i) {
    SensorSpec s = parseSensorEntry(rig.at(i), defaults);
    for (size_t j = 0; j < out.size(); ++j)
      if (out[j].name == s.name) rig.at(i)["name"].fail(fmt::format("sensor name '{}' is already used by sensor {} of the rig", s.name, j + 1));
    out.push_back(std::move(s));
  }
  return out;
}

std::string modalitiesText(const SensorSpec& s) {
  std::string m;
  for (const auto& [on, name] : {std::pair{s.rgb, "rgb"}, {s.gray, "gray"}, {s.depth, "depth"}})
    if (on) m += (m.empty() ? "" : "+") + std::string(name);
  return m;
}

std::string rigSummary(const std::vector<SensorSpec>& rig) {
  std::string out;
  for (const SensorSpec& s : rig)
    out += fmt::format("{}{}{}{} {}x{}", out.empty() ? "" : ", ", s.name, s.name.empty() ? "" : " ", modalitiesText(s), s.intrinsics.width,
                       s.intrinsics.height);
  return out;
}

}  // namespace binsynth
