#include "config/scene_file.h"

#include "assets/appearance.h"

#include "assets/model_loader.h"
#include "assets/primitives.h"
#include "config/camera_config.h"
#include "config/light_config.h"
#include "config/mesh_config.h"
#include "config/pose_config.h"
#include "config/render_config.h"
#include "config/sensor_config.h"
#include "core/error.h"

namespace binsynth {
namespace fs = std::filesystem;

ObjectLoader::ObjectLoader(Scene& scene, const MaterialLibrary& library) : scene_(scene), library_(library) {}

void ObjectLoader::defineMaterials(const YamlNode& materials) {
  for (const auto& name : materials.keys()) {
    const YamlNode m = materials[name];
    materialByName_[name] = scene_.addMaterial(parseMaterial(m, name, library_));
  }
}

int ObjectLoader::materialIndex(const std::string& name, const YamlNode& where) {
  if (auto it = materialByName_.find(name); it != materialByName_.end()) return it->second;
  Material m;
  if (name == "default" && !library_.hasPreset("default")) m.name = "default";
  else m = library_.preset(name, where);
  const int index = scene_.addMaterial(m);
  materialByName_[name] = index;
  return index;
}

static Model makePrimitive(const YamlNode& p) {
  const std::string type = p["type"].asString();
  Model model;
  model.source = "primitive:" + type;
  Model::Part part;
  auto positive = [](const YamlNode& n, size_t count) {
    auto v = n.asDoubles(count);
    for (double x : v)
      if (!(x > 0)) n.fail("sizes must be > 0");
    return v;
  };
  if (type == "box") {
    p.allowOnly({"type", "size"}, " for a box");
    const auto s = positive(p["size"], 3);
    part.mesh = makeBox({s[0], s[1], s[2]});
  } else if (type == "plane") {
    p.allowOnly({"type", "size"}, " for a plane");
    const auto s = positive(p["size"], 2);
    part.mesh = makePlane(s[0], s[1]);
  } else if (type == "bin") {
    p.allowOnly({"type", "inner_size", "wall"}, " for a bin");
    const auto s = positive(p["inner_size"], 3);
    const double wall = p.getDouble("wall", 5.0);
    if (!(wall > 0)) p["wall"].fail("wall thickness must be > 0");
    part.mesh = makeBin({s[0], s[1], s[2]}, wall);
  } else {
    p["type"].fail("unknown primitive '" + type + "' (box, plane, bin)");
  }
  model.parts.push_back(std::move(part));
  return model;
}

int ObjectLoader::loadModel(const YamlNode& obj) {
  const bool hasMesh = obj.has("mesh"), hasPrim = obj.has("primitive");
  if (hasMesh == hasPrim) obj.fail("give exactly one of 'mesh' (a file) or 'primitive'");
  if (hasPrim) {
    if (obj.has("units")) obj["units"].fail("'units' applies to mesh files; primitive sizes are mm");
    const YamlNode p = obj["primitive"];
    Model m = makePrimitive(p);
    validateModel(m, p.where(), false);
    scene_.models.push_back(std::make_shared<const Model>(std::move(m)));
    return static_cast<int>(scene_.models.size()) - 1;
  }
  const YamlNode meshNode = obj["mesh"];
  const fs::path path = meshPath(obj);
  const ModelLoadOptions opts = parseModelLoadOptions(obj, path);
  const std::string key = path.string() + "|" + std::to_string(toMillimetres(opts.units)) + "|" + (opts.dropDegenerate ? "r" : "");
  if (auto it = modelByKey_.find(key); it != modelByKey_.end()) return it->second;
  Model m;
  try {
    m = binsynth::loadModel(path, opts);
  } catch (const InputError& e) {
    meshNode.fail(e.what());
  }
  checkModelTextures(m, meshNode, path);
  scene_.models.push_back(std::make_shared<const Model>(std::move(m)));
  const int index = static_cast<int>(scene_.models.size()) - 1;
  modelByKey_[key] = index;
  return index;
}

void ObjectLoader::addObject(const YamlNode& obj) {
  obj.allowOnly({"name", "mesh", "primitive", "units", "repair", "material", "file_colors", "obj_id", "annotate", "pose"}, " for an object");
  const int modelIndex = loadModel(obj);
  const Model& model = *scene_.models[modelIndex];
  const Rigid3d worldFromModel = obj.has("pose") ? parsePose(obj["pose"]) : Rigid3d::Identity();
  const std::string name = obj.getString("name", "object" + std::to_string(scene_.instances.size()));
  int objId = 0;
  if (auto id = obj.optional("obj_id")) {
    objId = static_cast<int>(id->asIntIn(1, INT32_MAX));
  }
  Instance& inst = scene_.addInstance(name, modelIndex, worldFromModel, -1, objId);
  // Planes and bins are background by default; everything else gets masks.
  const bool background = obj.has("primitive") && obj["primitive"]["type"].asString() != "box";
  inst.annotated = obj.getBool("annotate", !background);
  // The file's own colours, textures and materials (assets/appearance.h) over the named preset
  // (or the default one), which fills in what the file lacks; file_colors: ignore = the preset alone.
  const std::optional<YamlNode> m = obj.optional("material");
  const int preset = m ? materialIndex(m->asString(), *m) : materialIndex("default", obj);
  const std::string fc = obj.getString("file_colors", "use");
  if (fc != "use" && fc != "ignore") obj["file_colors"].fail("file_colors must be use (the model's own colours and textures) or ignore (the preset alone)");
  const std::vector<Material> mats = partMaterials(model, scene_.materials[preset], fc == "use" ? FileAppearance::Use : FileAppearance::Ignore);
  std::map<int, int> slotToScene;  // parts that share a file slot share a scene material
  for (size_t p = 0; p < model.parts.size(); ++p) {
    const int slot = model.parts[p].materialSlot;
    const bool own = fc == "use" && ((slot >= 0 && slot < static_cast<int>(model.materials.size())) || !model.parts[p].mesh.colors.empty());
    if (!own) {
      inst.partMaterials[p] = preset;
      continue;
    }
    const int key = model.parts[p].mesh.colors.empty() ? slot : -2 - static_cast<int>(p);
    auto it = slotToScene.find(key);
    if (it == slotToScene.end()) it = slotToScene.emplace(key, scene_.addMaterial(mats[p])).first;
    inst.partMaterials[p] = it->second;
  }
}

Scene loadSceneFile(const fs::path& file, const SceneFileOptions& options, PathTracerSettings* render, SensorModel* sensor,
                    SceneRig* rigOut) {
  const YamlNode root = YamlNode::loadFile(file);
  root.expectMap();
  root.allowOnly({"camera", "materials", "objects", "lights", "render", "sensor"});
  Scene scene;
  SceneRig rig;
  const YamlNode cam = root["camera"];
  if (cam.has("rig")) {
    cam.allowOnly({"pose", "rig"}, " for a rig's camera (intrinsics go into each sensor)");
    SensorSpec defaults;
    defaults.rgbFormat = "png";
    if (auto sn = root.optional("sensor")) defaults.model = parseSensor(*sn);
    rig.sensors = parseRig(cam["rig"], defaults);
    rig.worldFromRig = parseWorldFromCam(cam["pose"]);
    scene.camera = rig.camera(0);
  } else {
    scene.camera = parseCamera(cam);
  }
  if (rigOut) *rigOut = rig;
  std::vector<fs::path> dirs = {fs::path(file).parent_path() / "materials"};
  dirs.insert(dirs.end(), options.materialDirs.begin(), options.materialDirs.end());
  MaterialLibrary library(dirs);
  ObjectLoader loader(scene, library);
  if (auto m = root.optional("materials")) loader.defineMaterials(*m);
  const YamlNode objects = root["objects"];
  objects.expectSequence();
  if (objects.size() == 0) objects.fail("the scene has no objects");
  for (size_t i = 0; i < objects.size(); ++i) loader.addObject(objects.at(i));
  if (auto lights = root.optional("lights")) {
    lights->expectSequence();
    int environments = 0;
    for (size_t i = 0; i < lights->size(); ++i) {
      scene.lights.push_back(parseLight(lights->at(i)));
      if (scene.lights.back().type == LightType::Environment && ++environments > 1)
        lights->at(i).fail("only one environment light per scene");
    }
  }
  if (auto r = root.optional("render")) {
    const PathTracerSettings parsed = parseRenderSettings(*r);
    if (render) *render = parsed;
  }
  if (auto sn = root.optional("sensor")) {
    const SensorModel parsed = parseSensor(*sn);
    if (sensor) *sensor = parsed;
  }
  return scene;
}

}  // namespace binsynth
