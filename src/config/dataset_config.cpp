#include "config/dataset_config.h"

#include "config/sensor_config.h"
#include "render/env_map.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "config/camera_config.h"
#include "config/material_library.h"
#include "config/mesh_config.h"
#include "image/image_io.h"
#include "config/render_config.h"
#include "config/symmetry_config.h"

namespace binsynth {
namespace fs = std::filesystem;

static std::pair<double, double> range(const YamlNode& n, double lo, double hi) {
  const auto v = n.asDoubles(2);
  if (v[0] > v[1]) n.fail("range [min, max] has min > max");
  if (v[0] < lo || v[1] > hi) n.fail("range must lie within [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return {v[0], v[1]};
}


// file_colors: use (default: the file's vertex colours, textures and material, the preset filling
// in the rest) | ignore (the preset alone).
static FileAppearance parseFileColors(const YamlNode& n) {
  const std::string v = n.getString("file_colors", "use");
  if (v == "use") return FileAppearance::Use;
  if (v == "ignore") return FileAppearance::Ignore;
  n["file_colors"].fail("file_colors must be use (the model's own colours and textures, the preset filling in the rest) or ignore (the preset alone)");
}

// parts_from: {bop_models: DIR, obj_ids: [...], sample: k, material, file_colors, + physics keys}:
// every chosen model of a BOP models folder (models_info.json and obj_XXXXXX.ply, mm) becomes a
// part type with weight 1, its models_info symmetries and the shared settings.
static void parsePartsFrom(const YamlNode& n, DatasetConfig& c) {
  n.allowOnly({"bop_models", "obj_ids", "sample", "material", "file_colors", "collision", "friction", "restitution", "density"}, " for parts_from");
  const YamlNode dirNode = n["bop_models"];
  const fs::path dir = (fs::path(n.file()).parent_path() / dirNode.asString()).lexically_normal();
  const fs::path infoFile = dir / "models_info.json";
  if (!fs::is_regular_file(infoFile)) dirNode.fail("'" + dir.string() + "' holds no models_info.json (give a BOP models folder)");
  std::ifstream in(infoFile);
  nlohmann::json info;
  try {
    info = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    dirNode.fail(infoFile.string() + ": not valid JSON: " + e.what());
  }
  if (!info.is_object()) dirNode.fail(infoFile.string() + ": must be a JSON object keyed by obj_id (BOP's models_info.json)");
  for (auto it = info.begin(); it != info.end(); ++it)
    if (it.key().empty() || it.key().find_first_not_of("0123456789") != std::string::npos || !it.value().is_object())
      dirNode.fail(infoFile.string() + ": key '" + it.key() + "' is not an obj_id with an object of model facts");
  std::vector<int> ids;
  if (auto v = n.optional("obj_ids")) {
    v->expectSequence();
    for (size_t i = 0; i < v->size(); ++i) {
      const int id = static_cast<int>(v->at(i).asIntIn(1, 999999));
      if (!info.contains(std::to_string(id))) v->at(i).fail(fmt::format("obj_id {} is not in {}", id, infoFile.string()));
      if (std::find(ids.begin(), ids.end(), id) != ids.end()) v->at(i).fail(fmt::format("obj_id {} is listed twice", id));
      ids.push_back(id);
    }
  } else {
    for (auto it = info.begin(); it != info.end(); ++it) ids.push_back(std::atoi(it.key().c_str()));
    std::sort(ids.begin(), ids.end());
  }
  if (ids.empty()) n.fail("no models to use");
  const FileAppearance appearance = parseFileColors(n);
  for (const int id : ids) {
    const std::string key = std::to_string(id);
    YAML::Node spec;  // the same keys as a part: entry, so that one parser checks them
    spec["mesh"] = (dir / fmt::format("obj_{:06d}.ply", id)).string();
    spec["units"] = "mm";
    spec["obj_id"] = id;
    for (const char* k : {"material", "collision", "friction", "restitution", "density"})
      if (n.has(k)) spec[k] = n[k].raw();
    PartType t;
    try {
      t.part = parsePartConfig(YamlNode(spec, std::make_shared<const std::string>(n.file()), n.path()));
    } catch (const InputError& e) {
      dirNode.fail(fmt::format("obj_id {}: {}", id, e.what()));
    }
    t.appearance = appearance;
    t.name = fmt::format("obj_{:06d}", id);
    try {
      t.symmetry = symmetriesFromJson(info[key], infoFile.string() + " obj_id " + key);
    } catch (const InputError& e) {
      dirNode.fail(e.what());
    }
    std::string which;
    if (const std::string p = symmetryFitProblem(*t.part.model, t.symmetry, which); !p.empty())
      dirNode.fail(fmt::format("{} obj_id {}: symmetries_{}: {}", infoFile.string(), id, which, p));
    c.parts.push_back(std::move(t));
  }
  if (auto v = n.optional("sample")) c.sampleTypes = static_cast<int>(v->asIntIn(1, static_cast<int64_t>(ids.size())));
}

static void parsePartTypes(const YamlNode& root, DatasetConfig& c) {
  const int forms = root.has("part") + root.has("parts") + root.has("parts_from");
  if (forms > 1) root.fail("give one of part (one type), parts (a list) or parts_from (a BOP models folder)");
  if (forms == 0) root.fail("missing key 'parts' (a list of part types), 'part' (one) or 'parts_from' (a BOP models folder)");
  if (root.has("parts_from")) {
    parsePartsFrom(root["parts_from"], c);
    c.count = parseCountRange(root["count"]);
    return;
  }
  std::vector<YamlNode> nodes;
  if (root.has("part")) {
    const YamlNode p = root["part"];
    if (p.isSequence()) p.fail("a list of part types goes under 'parts:'");
    nodes.push_back(p);
  } else {
    const YamlNode list = root["parts"];
    list.expectSequence();
    if (list.size() == 0) list.fail("parts needs at least one part type");
    for (size_t i = 0; i < list.size(); ++i) nodes.push_back(list.at(i));
  }
  const bool isList = root.has("parts");
  for (size_t i = 0; i < nodes.size(); ++i) {
    const YamlNode& n = nodes[i];
    std::vector<std::string> extra{"name", "symmetry", "file_colors"};
    if (isList) extra.insert(extra.end(), {"weight", "count"});
    PartType t;
    t.part = parsePartConfig(n, extra);
    if (!n.has("obj_id")) t.part.objId = static_cast<int>(i) + 1;
    t.appearance = parseFileColors(n);
    for (size_t j = 0; j < i; ++j)
      if (c.parts[j].part.objId == t.part.objId)
        (n.has("obj_id") ? n["obj_id"] : n).fail(fmt::format("obj_id {} is already used by part type {} (each type needs its own)", t.part.objId, j + 1));
    t.name = n.getString("name", std::to_string(t.part.objId));
    for (size_t j = 0; j < i; ++j)
      if (c.parts[j].name == t.name)
        (n.has("name") ? n["name"] : n)
            .fail(fmt::format("name '{}' is already used by part type {} (COCO would list two categories of one name)", t.name, j + 1));
    if (auto s = n.optional("symmetry")) {
      t.symmetry = parseSymmetry(*s);
      checkSymmetryFits(*s, *t.part.model, t.symmetry);
    }
    if (auto w = n.optional("weight")) {
      t.weight = w->asDouble();
      if (!(t.weight > 0 && t.weight < 1e9)) w->fail("weight must be > 0");
      if (n.has("count")) w->fail("give a type either its own count or a weight (a share of the scene's count), not both");
    }
    if (auto v = n.optional("count")) t.count = parseCountRange(*v);
    c.parts.push_back(std::move(t));
  }
  if (c.anySharedCount()) {
    c.count = parseCountRange(root["count"]);
  } else if (root.has("count")) {
    root["count"].fail("every part type gives its own count: remove the top-level count");
  }
}

// Every material name the config uses, resolved now at its node (a dataset config has no
// inline materials: presets come from materials/ beside it or binsynth's own).
static void checkMaterialNames(const YamlNode& root, const std::vector<fs::path>& dirs) {
  const MaterialLibrary library(dirs);
  const std::string hint = "or add materials/NAME.yaml beside the config";
  auto check = [&](const YamlNode& n) { library.preset(n.asString(), n, hint); };
  auto checkList = [&](const YamlNode& list) {
    for (size_t i = 0; i < list.size(); ++i) check(list.at(i));
  };
  if (auto p = root.optional("part"); p && p->has("material")) check((*p)["material"]);
  if (auto p = root.optional("parts_from"); p && p->has("material")) check((*p)["material"]);
  if (auto ps = root.optional("parts"))
    for (size_t i = 0; i < ps->size(); ++i)
      if (ps->at(i).has("material")) check(ps->at(i)["material"]);
  if (auto b = root.optional("bin"); b && b->has("material")) check((*b)["material"]);
  if (auto b = root.optional("bin_appearance"); b && b->has("materials")) checkList((*b)["materials"]);
  if (auto f = root.optional("floor_material")) check(*f);
  if (auto f = root.optional("floor"); f && f->has("material")) check((*f)["material"]);
  if (auto d = root.optional("distractors"); d && d->has("materials")) checkList((*d)["materials"]);
}

// A folder of PBR texture sets (assets/texture_sets.h), relative to the config; every image is
// decoded now.
static std::vector<TextureSet> parseTextureSetFolder(const YamlNode& n) {
  const fs::path dir = (fs::path(n.file()).parent_path() / n.asString()).lexically_normal();
  std::vector<TextureSet> sets;
  if (const std::string why = scanTextureSets(dir, sets); !why.empty()) n.fail(why);
  return sets;
}

static void parseTextureSetDraw(const YamlNode& n, TextureSetDraw& d) {
  d.sets = parseTextureSetFolder(n["textures"]);
  if (auto v = n.optional("tile_mm")) std::tie(d.tileMm.first, d.tileMm.second) = range(*v, 1, 1e5);
}

static void parseBinAppearance(const YamlNode& n, BinAppearance& look) {
  n.allowOnly({"materials", "hue_jitter_deg", "value_jitter", "textures", "tile_mm"}, " for bin_appearance");
  if (n.has("textures")) look.textures = parseTextureSetFolder(n["textures"]);
  if (auto v = n.optional("tile_mm")) std::tie(look.tileMm.first, look.tileMm.second) = range(*v, 1, 1e5);
  if (auto m = n.optional("materials")) {
    m->expectSequence();
    if (m->size() == 0) m->fail("materials needs at least one preset name");
    for (size_t i = 0; i < m->size(); ++i) look.materials.push_back(m->at(i).asString());
  }
  if (auto v = n.optional("hue_jitter_deg")) {
    look.hueJitterDeg = v->asDouble();
    if (!(look.hueJitterDeg >= 0 && look.hueJitterDeg <= 180)) v->fail("hue_jitter_deg must be in [0, 180]");
  }
  if (auto v = n.optional("value_jitter")) {
    look.valueJitter = v->asDouble();
    if (!(look.valueJitter >= 0 && look.valueJitter < 1)) v->fail("value_jitter must be in [0, 1)");
  }
}

static DistractorConfig parseDistractors(const YamlNode& n) {
  n.allowOnly({"count", "shapes", "size_mm", "meshes", "materials", "textures", "tile_mm"}, " for distractors");
  DistractorConfig dc;
  if (n.has("textures")) parseTextureSetDraw(n, dc.textures);
  if (auto v = n.optional("count")) {
    const auto r = v->isScalar() ? std::pair<double, double>{v->asDouble(), v->asDouble()} : range(*v, 0, 1000);
    if (r.first < 0 || r.second > 1000) v->fail("count must be in [0, 1000]");
    dc.count = {static_cast<int>(r.first), static_cast<int>(r.second)};
    if (dc.count.first != r.first || dc.count.second != r.second) v->fail("count must be whole numbers");
  }
  if (auto v = n.optional("shapes")) {
    v->expectSequence();
    dc.shapes.clear();
    for (size_t i = 0; i < v->size(); ++i) {
      const std::string shape = v->at(i).asString();
      if (shape != "box" && shape != "cylinder" && shape != "sphere") v->at(i).fail("unknown shape '" + shape + "' (box, cylinder, sphere)");
      dc.shapes.push_back(shape);
    }
  }
  if (auto v = n.optional("size_mm")) dc.sizeMm = range(*v, 1, 1000);
  if (auto v = n.optional("meshes")) {
    v->expectSequence();
    for (size_t i = 0; i < v->size(); ++i) {
      const YamlNode m = v->at(i);
      m.allowOnly({"mesh", "units", "repair"}, " for a distractor mesh");
      dc.meshes.push_back(loadMeshNode(m, "mesh"));
    }
  }
  if (auto v = n.optional("materials")) {
    v->expectSequence();
    if (v->size() == 0) v->fail("materials needs at least one preset name");
    dc.materials.clear();
    for (size_t i = 0; i < v->size(); ++i) dc.materials.push_back(v->at(i).asString());
  }
  if (dc.any() && dc.shapes.empty() && dc.meshes.empty()) n.fail("distractors need shapes or meshes to draw from");
  return dc;
}

static void parseFloor(const YamlNode& n, const YamlNode& root, FloorConfig& floor) {
  n.allowOnly({"material", "textures", "tile_mm"}, " for floor");
  if (n.has("material")) {
    if (root.has("floor_material")) n["material"].fail("give the floor material once: floor.material or floor_material");
    floor.material = n["material"].asString();
  }
  if (auto t = n.optional("textures")) {
    const std::string v = t->asString();
    if (v == "none") floor.textures = FloorConfig::Textures::None;
    else if (v == "procedural") floor.textures = FloorConfig::Textures::Procedural;
    else {
      const fs::path dir = fs::path(v).is_absolute() ? fs::path(v) : fs::path(root.file()).parent_path() / v;
      if (!fs::is_directory(dir)) t->fail("textures must be none, procedural or a folder of images; '" + dir.string() + "' is not a folder");
      // A folder of PBR texture sets (NAME/NAME_Color.png ...), else of plain images.
      std::vector<TextureSet> sets;
      const std::string setProblem = scanTextureSets(dir, sets);
      if (setProblem.empty()) {
        floor.sets = sets;
        floor.textures = FloorConfig::Textures::Sets;
        if (auto tm = n.optional("tile_mm")) std::tie(floor.tileMm.first, floor.tileMm.second) = range(*tm, 1, 1e5);
        return;
      }
      if (setProblem.find("holds no texture set") == std::string::npos) t->fail(setProblem);
      for (const auto& e : fs::directory_iterator(dir)) {
        std::string ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
        if (e.is_regular_file() && (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".exr" || ext == ".hdr" || ext == ".tif" || ext == ".tiff"))
          floor.textureFiles.push_back(fs::absolute(e.path()).lexically_normal().string());
      }
      if (floor.textureFiles.empty()) t->fail("folder '" + dir.string() + "' holds no images (png, jpg, exr, hdr, tif)");
      // Every texture is decoded now, not when a scene draws it halfway through the job.
      for (const std::string& f : floor.textureFiles)
        if (const std::string why = imageDecodeProblem(f); !why.empty()) t->fail(why + " (fix or remove it from the folder)");
      std::sort(floor.textureFiles.begin(), floor.textureFiles.end());  // the draw must not depend on directory order
      floor.textures = FloorConfig::Textures::Folder;
    }
  }
  if (auto v = n.optional("tile_mm")) std::tie(floor.tileMm.first, floor.tileMm.second) = range(*v, 1, 1e5);
}

static CameraSampling parseCameraSampling(const YamlNode& n) {
  CameraSampling cam;
  n.allowOnly({"preset", "resolution", "intrinsics", "fov_deg", "distortion", "cap_angle_deg", "height_mm", "look_jitter_mm", "roll_max_deg",
               "azimuth_deg", "rig"},
              " for camera");
  if (n.has("rig")) {
    for (const char* k : {"preset", "resolution", "intrinsics", "fov_deg", "distortion"})
      if (n.has(k)) n[k].fail(std::string(k) + " goes into each sensor of camera.rig (a rig has no camera of its own)");
  } else if (auto p = n.optional("preset")) {
    if (!intrinsicsPreset(p->asString(), cam.intrinsics))
      p->fail("unknown camera preset '" + p->asString() + "' (" + intrinsicsPresetNames() + ")");
    if (n.has("intrinsics")) n.fail("give either preset or resolution + intrinsics");
  } else if (n.has("intrinsics") || n.has("resolution") || n.has("fov_deg")) {
    cam.intrinsics = parseIntrinsics(n);
  }
  if (auto d = n.optional("distortion")) cam.intrinsics.distortion = parseDistortion(*d, cam.intrinsics);
  if (auto v = n.optional("cap_angle_deg")) {
    cam.capAngleDeg = v->asDouble();
    if (!(cam.capAngleDeg >= 0 && cam.capAngleDeg < 80)) v->fail("cap_angle_deg must be in [0, 80)");
  }
  if (auto v = n.optional("height_mm")) std::tie(cam.heightMin, cam.heightMax) = range(*v, 1, 1e5);
  // The look-at target stays within the height below the camera (a larger jitter turns the camera
  // away from the bin, or parallel to its up vector).
  if (auto v = n.optional("look_jitter_mm")) cam.lookJitter = v->asDoubleIn(0, 0.5 * cam.heightMin);
  if (auto v = n.optional("roll_max_deg")) cam.rollMaxDeg = v->asDoubleIn(0, 180);
  if (auto v = n.optional("azimuth_deg")) {
    const auto [a, b] = range(*v, -360, 360);
    if (b - a > 360) v->fail("azimuth_deg spans at most 360 degrees");
    cam.azimuthMin = a * 3.14159265358979323846 / 180, cam.azimuthMax = b * 3.14159265358979323846 / 180;
  }
  return cam;
}

static LightSampling parseLightSampling(const YamlNode& n) {
  LightSampling lights;
  n.allowOnly({"count", "intensity", "temperature_k", "height_mm", "spread_mm", "size_mm", "environment", "environment_maps"}, " for lights");
  if (auto v = n.optional("environment_maps")) {
    const fs::path dir = (fs::path(v->file()).parent_path() / v->asString()).lexically_normal();
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) v->fail("'" + dir.string() + "' is not a folder of environment maps");
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
      if (e.is_regular_file() && (ext == ".exr" || ext == ".hdr")) lights.environmentMaps.push_back(fs::absolute(e.path()).lexically_normal().string());
    }
    if (lights.environmentMaps.empty()) v->fail("'" + dir.string() + "' holds no environment maps (.exr, .hdr)");
    std::sort(lights.environmentMaps.begin(), lights.environmentMaps.end());
    for (const std::string& f : lights.environmentMaps) {
      if (const std::string why = imageDecodeProblem(f); !why.empty()) v->fail(why + " (fix or remove it from the folder)");
      try {
        EnvironmentMap(f, 0);  // its texels too (negative or non-finite ones), now; the map stays cached for the job
      } catch (const InputError& e) {
        v->fail(std::string(e.what()) + " (fix or remove it from the folder)");
      }
    }
  }
  if (auto v = n.optional("count")) {
    lights.count = parseCountRange(*v);
    if (lights.count.second > 16) v->fail("at most 16 lights");
  }
  if (auto v = n.optional("intensity")) std::tie(lights.intensityMin, lights.intensityMax) = range(*v, 0, 1e6);
  if (auto v = n.optional("temperature_k")) std::tie(lights.temperatureMin, lights.temperatureMax) = range(*v, 1000, 40000);
  if (auto v = n.optional("height_mm")) std::tie(lights.heightMin, lights.heightMax) = range(*v, 1, 1e5);
  if (auto v = n.optional("spread_mm")) lights.spread = v->asDoubleIn(0, 1e5);
  if (auto v = n.optional("size_mm")) lights.size = v->asDoubleIn(0, 1e5);
  if (auto v = n.optional("environment")) std::tie(lights.envMin, lights.envMax) = range(*v, 0, 1e6);
  return lights;
}

// The 16-bit depth holds z / depth_scale: the bin's surfaces (from its rim to about twice the
// camera height, for oblique rays to the floor) must neither saturate at 65535 nor fall into a
// handful of levels.
static void checkDepthScale(const YamlNode& n, double depthScale, const CameraSampling& camera, const BinSpec& bin) {
  const double nearMm = std::max(1.0, camera.heightMin - bin.innerSize.z()), farMm = 2 * camera.heightMax;
  if (farMm / depthScale > 65535)
    n.fail(fmt::format("{} mm per unit saturates the 16-bit depth at {:.0f} mm; the camera sees surfaces up to about {:.0f} mm", depthScale,
                       65535 * depthScale, farMm));
  if (nearMm / depthScale < 100)
    n.fail(fmt::format("{} mm per unit leaves the nearest surfaces (about {:.0f} mm) fewer than 100 depth levels", depthScale, nearMm));
}

static OutputConfig parseOutput(const YamlNode& n, const CameraSampling& camera, const BinSpec& bin) {
  OutputConfig out;
  n.allowOnly({"rgb_format", "jpeg_quality", "depth_scale", "visible_masks", "bop19_delta_mm", "depth"}, " for output");
  out.depth = n.getString("depth", out.depth);
  if (out.depth != "sensor" && out.depth != "clean" && out.depth != "both")
    n["depth"].fail("depth must be sensor (the sensor model's, in depth/), clean (the exact depth) or both (the sensor's in depth/, the exact one in depth_gt/)");
  out.rgbFormat = n.getString("rgb_format", out.rgbFormat);
  if (out.rgbFormat != "jpg" && out.rgbFormat != "png") n["rgb_format"].fail("rgb_format must be jpg (BOP PBR splits) or png");
  out.jpegQuality = static_cast<int>(n.getIntIn("jpeg_quality", out.jpegQuality, 1, 100));
  out.depthScale = n.getDouble("depth_scale", out.depthScale);
  if (!(out.depthScale > 0)) n["depth_scale"].fail("must be > 0");
  if (n.has("depth_scale")) checkDepthScale(n["depth_scale"], out.depthScale, camera, bin);
  if (auto v = n.optional("visible_masks")) {
    const std::string m = v->asString();
    if (m == "exact") out.visibility.mode = VisibleMaskMode::Exact;
    else if (m == "bop19") out.visibility.mode = VisibleMaskMode::Bop19;
    else v->fail("visible_masks must be exact (first-hit ids, a partition) or bop19 (the BOP toolkit's depth-tolerance rule)");
  }
  if (auto v = n.optional("bop19_delta_mm")) {
    if (out.visibility.mode != VisibleMaskMode::Bop19) v->fail("bop19_delta_mm needs visible_masks: bop19");
    out.visibility.deltaMm = v->asDouble();
    if (!(out.visibility.deltaMm >= 0 && out.visibility.deltaMm <= 1000)) v->fail("bop19_delta_mm must be in [0, 1000]");
  }
  return out;
}

// c.rig: camera.rig's sensors (defaults from sensor and output), else the single camera.
static void parseRigOrCamera(const YamlNode& root, DatasetConfig& c) {
  SensorSpec single;
  single.intrinsics = c.camera.intrinsics;
  single.model = c.sensor;
  single.rgbFormat = c.output.rgbFormat;
  single.depthScale = c.output.depthScale;
  const auto cam = root.optional("camera");
  if (!cam || !cam->has("rig")) {
    c.rig = {single};
    return;
  }
  const YamlNode rig = (*cam)["rig"];
  c.rig = parseRig(rig, single);
  for (size_t i = 0; i < rig.size(); ++i)
    if (rig.at(i).has("depth_scale")) checkDepthScale(rig.at(i)["depth_scale"], c.rig[i].depthScale, c.camera, c.bin);
  c.camera.intrinsics = c.rig[0].intrinsics;
  if (c.output.depth == "both" && std::none_of(c.rig.begin(), c.rig.end(), [](const SensorSpec& s) { return s.depth; }))
    root["output"]["depth"].fail("depth: both, but no sensor of the rig has the depth modality");
}

DatasetConfig parseDatasetConfig(const std::string& file, const std::vector<fs::path>& materialDirs) {
  return parseDatasetConfig(YamlNode::loadFile(file), materialDirs);
}

DatasetConfig parseDatasetConfig(const YamlNode& root, const std::vector<fs::path>& materialDirs) {
  root.allowOnly({"seed", "scenes", "views", "name", "first_scene", "part", "parts", "parts_from", "count", "bin", "bin_appearance", "floor_material", "floor", "distractors", "drop", "simulation",
                  "decomposition", "camera", "lights", "materials", "render", "output", "sensor", "pick"});
  DatasetConfig c;
  c.seed = static_cast<uint64_t>(root.getIntIn("seed", 1, 0, INT64_MAX));
  if (auto v = root.optional("scenes")) {
    c.scenes = static_cast<int>(v->asIntIn(1, 1'000'000));
  }
  if (auto v = root.optional("views")) {
    c.views = static_cast<int>(v->asIntIn(1, 1000));
  }
  c.name = root.getString("name", c.name);
  c.firstScene = static_cast<int>(root.getIntIn("first_scene", 0, 0, 999000000));
  c.configJson = root.toJson();
  parsePartTypes(root, c);
  c.bin = parseBinSpec(root["bin"], &c.binLook.material);
  c.binWhere = root["bin"].where();
  c.countWhere = root.has("count") ? root["count"].where() : root.where();
  c.floor.material = root.getString("floor_material", c.floor.material);
  if (auto b = root.optional("bin_appearance")) parseBinAppearance(*b, c.binLook);
  if (auto d = root.optional("distractors")) c.distractors = parseDistractors(*d);
  if (auto f = root.optional("floor")) parseFloor(*f, root, c.floor);
  auto drop = root.optional("drop");
  auto sim = root.optional("simulation");
  parseDropSettings(drop ? &*drop : nullptr, sim ? &*sim : nullptr, c.drop);
  auto dec = root.optional("decomposition");
  c.decomposition = parseDecomposition(dec ? &*dec : nullptr);
  if (auto cam = root.optional("camera")) c.camera = parseCameraSampling(*cam);
  if (auto l = root.optional("lights")) c.lights = parseLightSampling(*l);
  if (auto m = root.optional("materials")) {
    m->allowOnly({"albedo_jitter", "roughness_jitter", "textures", "tile_mm", "share"}, " for materials");
    if (m->has("textures")) {
      parseTextureSetDraw(*m, c.partTextures);
      c.partTextures.share = m->getDoubleIn("share", 1.0, 0, 1);
    } else if (m->has("share") || m->has("tile_mm")) {
      m->fail("share and tile_mm go with textures (a folder of PBR texture sets for the parts)");
    }
    c.albedoJitter = m->getDouble("albedo_jitter", c.albedoJitter);
    c.roughnessJitter = m->getDouble("roughness_jitter", c.roughnessJitter);
  }
  c.render.spp = 64;
  c.render.maxBounces = 4;
  if (auto r = root.optional("render")) c.render = parseRenderSettings(*r, c.render);
  if (auto o = root.optional("output")) c.output = parseOutput(*o, c.camera, c.bin);
  if (!(root.has("output") && root["output"].has("depth_scale"))) {
    // Not given: 0.1 mm (BOP's usual), or the first coarser step that holds the farthest surface
    // (about twice the camera height) below 65535.
    const double farMm = 2 * c.camera.heightMax;
    for (double s : {0.1, 0.2, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0}) {
      c.output.depthScale = s;
      if (s * 65535 >= farMm) break;
    }
    if (c.output.depthScale > 0.1)
      spdlog::info("{}: output.depth_scale {} mm per unit, so that surfaces up to {:.0f} mm fit the 16-bit depth", root.file(), c.output.depthScale, farMm);
  }
  if (auto s = root.optional("sensor")) c.sensor = parseSensor(*s);
  parseRigOrCamera(root, c);
  if (auto p = root.optional("pick")) c.pick = parsePickConfig(*p);
  checkMaterialNames(root, materialDirs);
  return c;
}

}  // namespace binsynth
