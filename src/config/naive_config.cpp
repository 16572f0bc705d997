#include "config/naive_config.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include "config/camera_config.h"
#include "config/material_library.h"
#include "config/mesh_config.h"
#include "config/pose_config.h"
#include "config/render_config.h"
#include "image/image_io.h"

namespace binsynth {
namespace fs = std::filesystem;

namespace {

std::pair<double, double> range(const YamlNode& n, double lo, double hi) {
  const auto v = n.asDoubles(2);
  if (v[0] > v[1]) n.fail("range [min, max] has min > max");
  if (v[0] < lo || v[1] > hi) n.fail(fmt::format("range must lie within [{}, {}]", lo, hi));
  return {v[0], v[1]};
}

std::vector<NaiveObject> parseObjects(const YamlNode& list, const MaterialLibrary& lib) {
  list.expectSequence();
  if (list.size() == 0) list.fail("objects must list at least one part");
  std::vector<NaiveObject> out;
  std::set<int> ids;
  for (size_t i = 0; i < list.size(); ++i) {
    const YamlNode n = list.at(i);
    n.allowOnly({"name", "mesh", "units", "repair", "obj_id", "color", "material", "file_colors"}, " for an object");
    NaiveObject o;
    o.model = loadMeshNode(n);
    o.name = n.getString("name", meshPath(n).stem().string());
    o.objId = static_cast<int>(n.getIntIn("obj_id", static_cast<int64_t>(i) + 1, 1, 999999));
    if (!ids.insert(o.objId).second) n["obj_id"].fail(fmt::format("obj_id {} is used twice", o.objId));
    if (auto c = n.optional("color")) o.color = parseVec3(*c) / 255.0;
    o.material = lib.preset(n.getString("material", "grey_abs"), n.has("material") ? n["material"] : n);
    if (auto f = n.optional("file_colors")) {
      const std::string v = f->asString();
      if (v != "use" && v != "ignore") f->fail("file_colors must be use (the model's own colours and textures) or ignore (color and material only)");
      o.appearance = v == "use" ? FileAppearance::Use : FileAppearance::Ignore;
    }
    out.push_back(o);
  }
  return out;
}

std::vector<AugmentParams> parseAugment(const YamlNode& list, NaiveConfig& c) {
  list.expectSequence();
  std::vector<AugmentParams> ops;
  for (size_t i = 0; i < list.size(); ++i) {
    const YamlNode n = list.at(i);
    n.allowOnly({"type", "p", "range", "per_channel", "size", "channel_p"}, " for an augmentation");
    AugmentParams p;
    p.type = n["type"].asString();
    p.probability = n.getDoubleIn("p", 0.5, 0, 1);
    if (p.type == "crop") {  // geometric: the job changes K instead (masks and poses stay exact)
      c.cropProbability = p.probability;
      if (auto r = n.optional("range")) c.cropMax = range(*r, 0, 0.45).second;
      continue;
    }
    // Each operation's valid range (values past these make black, white or empty images).
    static const std::map<std::string, std::pair<double, double>> limits = {
        {"gaussian_blur", {0, 20}}, {"motion_blur", {0, 100}}, {"add", {-255, 255}}, {"multiply", {0, 10}},
        {"contrast", {0, 10}},      {"noise", {0, 255}},       {"coarse_dropout", {0, 1}}, {"invert", {0, 1}}};
    const auto lim = limits.find(p.type);
    const std::pair<double, double> allowed = lim == limits.end() ? std::pair<double, double>{-1e4, 1e4} : lim->second;
    if (auto r = n.optional("range")) std::tie(p.lo, p.hi) = range(*r, allowed.first, allowed.second);
    p.perChannel = n.getDoubleIn("per_channel", 0, 0, 1);
    p.size = n.getDoubleIn("size", p.size, 1e-4, 1);
    p.channelProbability = n.getDoubleIn("channel_p", p.channelProbability, 0, 1);
    try {
      makeAugmentation(p);
    } catch (const std::invalid_argument& e) {
      std::string known = "crop";
      for (const std::string& t : augmentationTypes()) known += ", " + t;
      n["type"].fail(std::string(e.what()) + " (known: " + known + ")");
    }
    ops.push_back(p);
  }
  return ops;
}

void parseShading(const YamlNode& n, NaiveConfig& c) {
  n.allowOnly({"type", "ambient", "diffuse", "specular", "light_box_cam", "light_jitter", "color_jitter", "path_tracer"}, " for shading");
  const std::string type = n.getString("type", "phong");
  if (type != "phong" && type != "path") n["type"].fail("shading type must be phong or path");
  c.pathTraced = type == "path";
  c.light.ambient = n.getDoubleIn("ambient", c.light.ambient, 0, 4);
  c.light.diffuse = n.getDoubleIn("diffuse", c.light.diffuse, 0, 4);
  c.light.specular = n.getDoubleIn("specular", c.light.specular, 0, 4);
  if (auto v = n.optional("light_box_cam")) {
    v->expectSequence();
    if (v->size() != 2) v->fail("light_box_cam is [[xmin, ymin, zmin], [xmax, ymax, zmax]] (mm, OpenCV camera frame)");
    c.lightMin = parseVec3(v->at(0));
    c.lightMax = parseVec3(v->at(1));
    if (!(c.lightMin.array() <= c.lightMax.array()).all()) v->fail("light_box_cam: min must not exceed max");
    if (!(c.lightMin.cwiseAbs().maxCoeff() <= 1e6 && c.lightMax.cwiseAbs().maxCoeff() <= 1e6)) v->fail("light_box_cam must lie within 1e6 mm");
  }
  c.lightJitter = n.getDoubleIn("light_jitter", c.lightJitter, 0, 1);
  c.colorJitter = n.getDoubleIn("color_jitter", c.colorJitter, 0, 1);
  c.pathTracer.spp = 16;
  c.pathTracer.maxBounces = 2;
  if (auto p = n.optional("path_tracer")) c.pathTracer = parseRenderSettings(*p, c.pathTracer);
}

void parseBackgrounds(const YamlNode& n, NaiveConfig& c) {
  n.allowOnly({"folder", "min_scale"}, " for backgrounds");
  if (auto f = n.optional("folder")) {
    c.backgroundFolder = fs::path(n.file()).parent_path() / f->asString();
    if (!fs::is_directory(c.backgroundFolder)) f->fail("no such folder: " + c.backgroundFolder.string());
  }
  c.backgroundMinScale = n.getDoubleIn("min_scale", c.backgroundMinScale, 0.01, 1);
}

}  // namespace

bool naiveDirectionsFit(const NaiveConfig& c) {
  if (c.maxInstances <= 1) return true;
  // Discs of radius r (half the minimum angle, on the tangent plane z = 1) with centres in the
  // window [-a, a] x [-b, b] lie in the window grown by r. Drawn one after another with redraws
  // (random sequential packing), they jam before covering about half of it: measured by
  // simulation, 26 % of placements of 19 discs jam at 43 % cover, 99 % of 20 at 52 %. Up to 47 %,
  // drawTranslations' restarts find a placement; past it, refused.
  const double r = std::tan(0.5 * std::acos(kNaiveMaxDirectionCos));
  const double a = c.positionFraction * c.k.width / c.k.fx, b = c.positionFraction * c.k.height / c.k.fy;
  return c.maxInstances * 3.14159265358979323846 * r * r <= 0.47 * (2 * a + 2 * r) * (2 * b + 2 * r);
}

NaiveConfig parseNaiveConfig(const std::string& file, const std::vector<fs::path>& materialDirs) {
  const YamlNode root = YamlNode::loadFile(file);
  root.allowOnly({"name", "objects", "images", "images_per_chunk", "camera", "instances", "distance_mm", "position_fraction", "shading",
                  "backgrounds", "augment", "output", "seed"});
  NaiveConfig c;
  c.configJson = root.toJson();
  const MaterialLibrary lib(materialDirs);
  c.name = root.getString("name", c.name);
  c.objects = parseObjects(root["objects"], lib);
  c.images = static_cast<int>(root.getIntIn("images", c.images, 1, 1'000'000'000));
  c.imagesPerChunk = static_cast<int>(root.getIntIn("images_per_chunk", std::min(c.images, c.imagesPerChunk), 1, 1000));
  if (c.images % c.imagesPerChunk != 0)
    (root.has("images_per_chunk") ? root["images_per_chunk"] : root["images"])
        .fail(fmt::format("images ({}) must be a multiple of images_per_chunk ({}): every chunk is a BOP scene of equal size", c.images, c.imagesPerChunk));
  if (auto cam = root.optional("camera")) {
    cam->allowOnly({"resolution", "intrinsics", "fov_deg"}, " for camera");
    c.k = parseIntrinsics(*cam);
    checkIntrinsics(c.k, *cam);
  }
  if (auto v = root.optional("instances")) {
    const auto r = range(*v, 1, 254);
    c.minInstances = static_cast<int>(r.first), c.maxInstances = static_cast<int>(r.second);
  }
  if (auto v = root.optional("distance_mm")) {
    const auto d = v->asDoubles(3);
    if (!(d[0] > 0 && d[0] <= d[1] && d[1] <= d[2] && d[2] <= 1e6))
      v->fail("distance_mm is [min, mode, max] (a triangular distribution), 0 < min <= mode <= max <= 1e6");
    c.distanceMin = d[0], c.distanceMode = d[1], c.distanceMax = d[2];
  }
  c.positionFraction = root.getDoubleIn("position_fraction", c.positionFraction, 0, 1);
  if (!naiveDirectionsFit(c))
    (root.has("position_fraction") ? root["position_fraction"] : root["instances"])
        .fail(fmt::format("{} instances cannot lie {:.1f} degrees apart within position_fraction {} of the view (the reference redraws "
                          "until they do); raise position_fraction or lower the instance count",
                          c.maxInstances, std::acos(kNaiveMaxDirectionCos) * 180 / 3.14159265358979323846, c.positionFraction));
  if (auto s = root.optional("shading")) parseShading(*s, c);
  if (auto b = root.optional("backgrounds")) parseBackgrounds(*b, c);
  if (auto a = root.optional("augment")) c.augment = parseAugment(*a, c);
  if (auto o = root.optional("output")) {
    o->allowOnly({"rgb_format", "jpeg_quality", "visible_masks"}, " for output");
    c.rgbFormat = o->getString("rgb_format", c.rgbFormat);
    if (c.rgbFormat != "jpg" && c.rgbFormat != "png") (*o)["rgb_format"].fail("rgb_format must be jpg or png");
    c.jpegQuality = static_cast<int>(o->getIntIn("jpeg_quality", c.jpegQuality, 1, 100));
    if (auto v = o->optional("visible_masks")) {
      const std::string m = v->asString();
      if (m == "exact") c.visibility.mode = VisibleMaskMode::Exact;
      else if (m == "bop19") c.visibility.mode = VisibleMaskMode::Bop19;
      else v->fail("visible_masks must be exact or bop19");
    }
  }
  c.seed = static_cast<uint64_t>(root.getIntIn("seed", 1, 0, INT64_MAX));
  return c;
}

}  // namespace binsynth
