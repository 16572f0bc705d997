#include "jobs/scene_producer.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>

#include "config/material_library.h"
#include "core/error.h"
#include "core/rng.h"
#include "dataset/encode.h"
#include "jobs/pile_scene.h"
#include "jobs/scene_randomizer.h"
#include "render/ground_truth.h"
#include "render/render_rgb.h"
#include "sensor/sensor_model.h"

namespace binsynth {
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

JobAssets prepareAssets(const DatasetConfig& cfg, const ProducerOptions& opts) {
  MaterialLibrary library(opts.materialDirs);
  const YamlNode here = YamlNode::loadString("{}", "dataset config");
  JobAssets a;
  for (const PartType& t : cfg.parts) a.typeMats.push_back(library.preset(t.part.material, here));
  a.floorMat = library.preset(cfg.floor.material, here);
  for (const std::string& name : cfg.binLook.materials.empty() ? std::vector<std::string>{cfg.binLook.material} : cfg.binLook.materials)
    a.binPresets.push_back(library.preset(name, here));
  if (cfg.distractors.any())
    for (const std::string& name : cfg.distractors.materials) a.distractorPresets.push_back(library.preset(name, here));
  try {
    for (const PartType& t : cfg.parts) checkModelFitsBin(*t.part.model, cfg.bin);
  } catch (const InputError& e) {
    throw InputError(cfg.binWhere + ": " + e.what());
  }
  const auto t0 = Clock::now();
  for (const PartType& t : cfg.parts) a.typePhys.push_back(makePartPhysics(t.part, cfg.decomposition, opts.cacheDir));
  a.collisionSeconds = since(t0);
  // The fullest scene the config can ask for: every type at its maximum (shared counts split by weight).
  double shared = 0;
  for (const PartType& t : cfg.parts) shared += t.count ? 0 : t.weight;
  std::vector<DropKind> most;
  for (size_t i = 0; i < cfg.parts.size(); ++i) {
    const PartType& t = cfg.parts[i];
    most.push_back({a.typePhys[i], t.count ? t.count->second : static_cast<int>(std::ceil(cfg.count.second * t.weight / shared))});
  }
  try {
    checkDropFits(most, cfg.bin);
  } catch (const InputError& e) {
    throw InputError(cfg.countWhere + ": " + e.what());
  }
  return a;
}

Pile settlePile(int k, const DatasetConfig& cfg, const JobAssets& a) {
  Pile p;
  Rng countRng(deriveSeed(cfg.seed, k, "count"));
  p.asked = drawPartCounts(countRng, cfg);
  p.placed.assign(cfg.parts.size(), 0);
  DropSpec spec = cfg.drop;
  spec.seed = deriveSeed(cfg.seed, k, "drop");
  Rng distractorRng(deriveSeed(cfg.seed, k, "distractors"));
  p.distractors = drawDistractors(distractorRng, cfg.distractors, a.distractorPresets);
  std::vector<DropKind> kinds;
  for (size_t t = 0; t < cfg.parts.size(); ++t) {
    kinds.push_back({a.typePhys[t], p.asked[t]});
    p.kinds.push_back({BodyKind::Role::Part, static_cast<int>(t)});
    p.partsAsked += p.asked[t];
  }
  spec.count = p.partsAsked;
  for (size_t j = 0; j < p.distractors.size(); ++j) {
    kinds.push_back({p.distractors[j].physics, 1});
    p.kinds.push_back({BodyKind::Role::Distractor, static_cast<int>(j)});
  }
  p.drop = dropMixed(kinds, cfg.bin, spec);
  for (size_t i = 0; i < p.drop.worldFromModel.size(); ++i) {
    const BodyKind& b = p.kinds[p.drop.kind[i]];
    if (b.role == BodyKind::Role::Part) p.parts.push_back({b.index, p.drop.worldFromModel[i]}), ++p.placed[b.index];
  }
  if (!p.drop.removed.empty())
    spdlog::warn("scene {}: {} of {} bodies removed after settling: {}", k, p.drop.removed.size(), p.drop.asked, removalSummary(p.drop.removed));
  // A scene without parts would be written with full, empty labels: an error, not a warning.
  if (p.partsAsked > 0 && p.parts.empty())
    throw std::runtime_error(fmt::format("scene {}: none of the {} parts asked for was placed in the bin{}{}", k, p.partsAsked,
                                         p.drop.warnings.empty() ? "" : ": ", p.drop.warnings.empty() ? "" : p.drop.warnings[0]));
  return p;
}

// What the drop did, for scene_physics.json: `binsynth validate` re-measures the overlaps from
// scene_gt and the models against it.
nlohmann::json scenePhysicsRecord(const Pile& pile, const DatasetConfig& cfg) {
  const DropResult& drop = pile.drop;
  json removed = json::array();
  for (const auto& r : drop.removed) removed.push_back({{"spawn_index", r.spawnIndex}, {"reason", r.reason}});
  json rec = {{"bodies_asked", drop.asked},
          {"bodies_placed", drop.worldFromModel.size()},
          {"parts_asked", pile.partsAsked},
          {"parts_placed", pile.parts.size()},
          {"removed", removed},
          {"penetration_measured_on", "posed render meshes"},
          {"max_penetration_limit_mm", cfg.drop.sim.maxPenetration},
          {"max_penetration_part_part_mm", drop.maxPenetrationParts},
          {"p99_penetration_part_part_mm", drop.p99PenetrationParts},
          {"max_penetration_part_bin_mm", drop.maxPenetrationBin},
          {"pile_top_mm", drop.pileTop},
          {"bin", {{"inner_size_mm", {cfg.bin.innerSize.x(), cfg.bin.innerSize.y(), cfg.bin.innerSize.z()}},
                   {"wall_mm", cfg.bin.wall},
                   {"mesh", bool(cfg.bin.mesh)},
                   {"frame", "world: floor top at z = 0, centred on the origin; scene_camera's cam_R_w2c / cam_t_w2c map it to the camera"}}},
          {"warnings", drop.warnings},
          {"settled", drop.settled},
          {"simulated_seconds", drop.simulatedSeconds}};
  if (cfg.bin.wallSlopeDeg > 0) rec["bin"]["wall_slope_deg"] = cfg.bin.wallSlopeDeg;
  if (cfg.parts.size() > 1) {
    json perType = json::array();
    for (size_t t = 0; t < cfg.parts.size(); ++t)
      perType.push_back({{"obj_id", cfg.parts[t].part.objId}, {"asked", pile.asked[t]}, {"placed", pile.placed[t]}});
    rec["parts_per_type"] = perType;
  }
  return rec;
}


// The pile, bin and floor appearance, distractors, jittered part materials and lights.
Scene dressScene(int k, const DatasetConfig& cfg, const JobAssets& a, const Pile& pile) {
  Rng binRng(deriveSeed(cfg.seed, k, "bin-appearance"));
  Material binMat = drawBinMaterial(binRng, a.binPresets, cfg.binLook.hueJitterDeg, cfg.binLook.valueJitter);
  // Texture sets draw from streams of their own: configs without them keep their bytes.
  if (!cfg.binLook.textures.empty()) {
    Rng r(deriveSeed(cfg.seed, k, "bin-texture"));
    binMat = drawTextureSet(r, binMat, cfg.binLook.textures, cfg.binLook.tileMm);
  }
  Rng floorRng(deriveSeed(cfg.seed, k, "floor"));
  const Material floor = drawFloorMaterial(floorRng, a.floorMat, cfg, floorPlaneSize(cfg.bin));
  std::vector<PileModel> types;
  Rng partTexRng(deriveSeed(cfg.seed, k, "part-texture"));
  for (size_t t = 0; t < cfg.parts.size(); ++t) {
    const Model& model = *cfg.parts[t].part.model;
    std::vector<Material> mats = partMaterials(model, a.typeMats[t], cfg.parts[t].appearance);
    if (cfg.partTextures.any() && partTexRng.uniform() < cfg.partTextures.share)
      mats.assign(model.parts.size(), drawTextureSet(partTexRng, a.typeMats[t], cfg.partTextures.sets, cfg.partTextures.tileMm));
    types.push_back({cfg.parts[t].part.model, cfg.parts[t].part.objId, a.typeMats[t], mats});
  }
  Scene scene = buildPileScene(types, pile.parts, cfg.bin, binMat, floor, PinholeCamera{cfg.camera.intrinsics, Rigid3d::Identity()});
  Rng distractorTexRng(deriveSeed(cfg.seed, k, "distractor-texture"));
  for (size_t i = 0; i < pile.drop.worldFromModel.size(); ++i) {
    const BodyKind& b = pile.kinds[pile.drop.kind[i]];
    if (b.role != BodyKind::Role::Distractor) continue;
    const int j = b.index;
    const Distractor& d = pile.distractors[j];
    scene.models.push_back(d.model);
    const int mat = scene.addMaterial(cfg.distractors.textures.any() ? drawTextureSet(distractorTexRng, d.material, cfg.distractors.textures.sets,
                                                                                      cfg.distractors.textures.tileMm)
                                                                   : d.material);
    scene.addInstance("distractor" + std::to_string(j), static_cast<int>(scene.models.size()) - 1, pile.drop.worldFromModel[i], mat).annotated = false;
  }
  // Each part's material: its type's preset, jittered.
  Rng matRng(deriveSeed(cfg.seed, k, "materials"));
  for (Instance& inst : scene.instances)
    if (inst.annotated)
      for (int& m : inst.partMaterials) {
        const Material base = scene.materials[m];
        m = scene.addMaterial(jitterMaterial(matRng, base, cfg.albedoJitter, cfg.roughnessJitter));
      }
  Rng lightRng(deriveSeed(cfg.seed, k, "lights"));
  scene.lights = sampleLights(lightRng, cfg);
  Rng envRng(deriveSeed(cfg.seed, k, "environment"));
  drawEnvironmentMap(envRng, cfg, scene.lights);
  return scene;
}

// The render surface of every instance, in buildPileScene's and dressScene's order: the bin (a
// user mesh's, else its boxes), the floor, the parts, then the distractors.
PickScene pickSceneOf(const ProducedScene& s, const DatasetConfig& cfg, const JobAssets& a) {
  PickScene p;
  p.scene = &s.scene;
  p.bin = cfg.bin;
  p.bvh = s.watertight.get();
  p.surfaces.push_back(cfg.bin.mesh ? makePartSurface(*cfg.bin.mesh) : nullptr);
  p.surfaces.push_back(nullptr);
  for (const PlacedPart& part : s.pile.parts) p.surfaces.push_back(a.typePhys[part.type].surface);
  for (size_t i = 0; i < s.pile.drop.worldFromModel.size(); ++i) {
    const BodyKind& b = s.pile.kinds[s.pile.drop.kind[i]];
    if (b.role == BodyKind::Role::Distractor) p.surfaces.push_back(s.pile.distractors[b.index].physics.surface);
  }
  p.surfaces.resize(s.scene.instances.size());
  return p;
}

}  // namespace

SceneProducer::SceneProducer(DatasetConfig cfg, const ProducerOptions& options) : cfg_(std::move(cfg)), assets_(prepareAssets(cfg_, options)) {}

std::unique_ptr<ProducedScene> SceneProducer::scene(int k) const {
  auto s = std::make_unique<ProducedScene>();
  s->id = k;
  auto t0 = Clock::now();
  s->pile = settlePile(k, cfg_, assets_);
  s->physicsSeconds = since(t0);
  s->physicsRecord = scenePhysicsRecord(s->pile, cfg_);
  s->scene = dressScene(k, cfg_, assets_, s->pile);
  // Every view's camera from one stream, in view order (the draws of one camera at a time).
  Rng camRng(deriveSeed(cfg_.seed, k, "camera"));
  for (int v = 0; v < cfg_.views; ++v) s->worldFromRig.push_back(sampleCamera(camRng, cfg_));
  s->scene.camera = camera(*s, 0, 0);
  t0 = Clock::now();
  s->watertight = std::make_unique<const EmbreeScene>(s->device, s->scene);  // ground truth
  s->fast = std::make_unique<const EmbreeScene>(s->device, s->scene, BvhPrecision::Fast);
  s->lights = std::make_unique<const LightSet>(s->scene.lights);  // the pile scene is centred on the bin floor (the origin)
  s->textures = std::make_unique<const TextureCache>(s->scene);
  s->bvhSeconds = since(t0);
  if (cfg_.pick.enabled) {
    t0 = Clock::now();
    s->pickScene = pickSceneOf(*s, cfg_, assets_);
    s->pick = pickScene(s->pickScene, cfg_.pick);
    s->pickSeconds = since(t0);
  }
  return s;
}

PinholeCamera SceneProducer::camera(const ProducedScene& s, int v, int sensor) const {
  const SensorSpec& spec = cfg_.rig.at(sensor);
  return {spec.intrinsics, s.worldFromRig.at(v) * spec.rigFromSensor};
}

SensorFrame SceneProducer::frame(ProducedScene& s, int v, int sensor) const {
  if (v < 0 || v >= cfg_.views) throw InputError(fmt::format("view {}: the config has views 0-{}", v, cfg_.views - 1));
  if (sensor < 0 || sensor >= sensors()) throw InputError(fmt::format("sensor {}: the config's rig has sensors 0-{}", sensor, sensors() - 1));
  const SensorSpec& spec = cfg_.rig[sensor];
  const int k = s.id;
  // Seed purposes: sensor 0 keeps a single camera's, so that configs without a rig keep their bytes.
  const std::string tag = sensor == 0 ? "" : "/" + spec.name;
  const uint64_t viewKey = static_cast<uint64_t>(k) * 1000 + v;
  std::lock_guard<std::mutex> one(s.rendering);  // the BVHs read s.scene.camera
  s.scene.camera = camera(s, v, sensor);
  SensorFrame f;
  f.scene = k;
  f.view = v;
  f.sensor = sensor;
  f.camera = s.scene.camera;
  GroundTruthOptions gto;
  gto.amodalDepth = cfg_.output.visibility.mode == VisibleMaskMode::Bop19;
  auto t0 = Clock::now();
  f.gt = renderGroundTruth(*s.watertight, gto);
  f.groundTruthSeconds = since(t0);
  Rng sensorRng(deriveSeed(cfg_.seed, viewKey, "sensor" + tag));
  if (spec.renders()) {
    t0 = Clock::now();
    PathTracerSettings pts = cfg_.render;
    pts.seed = deriveSeed(cfg_.seed, viewKey, "render" + tag);
    ImageF rgb = renderRgb(*s.fast, *s.lights, *s.textures, pts, f.gt);
    f.renderSeconds = since(t0);
    t0 = Clock::now();
    // The sensor changes only the images written (docs/sensors.md); labels stay exact. A grey
    // sensor sees the luminance, with the noise of one channel.
    ImageF y = spec.gray ? luminance(rgb) : ImageF();
    if (spec.rgb) {
      applyRgbSensor(spec.model.rgb, rgb, sensorRng);
      f.rgb = toSrgb8(rgb);
    }
    if (spec.gray) {
      applyRgbSensor(spec.model.rgb, y, sensorRng);
      if (spec.grayBits == 16) f.gray16 = toSrgb16(y);
      else f.gray = toSrgb8(y);
    }
    f.sensorSeconds = since(t0);
  }
  t0 = Clock::now();
  if (spec.depth)
    f.depth = cfg_.output.depth == "clean" ? cleanDepth(f.gt) : sensorDepth(spec.model.depth, s.scene, f.gt, s.watertight.get(), sensorRng);
  f.sensorSeconds += since(t0);
  t0 = Clock::now();
  f.labels = deriveLabels(s.scene, f.camera, f.gt, spec.depthScale, cfg_.output.visibility);
  f.labelSeconds = since(t0);
  if (cfg_.pick.enabled) {
    t0 = Clock::now();
    f.pick = pickImageJson(s.pick, pickSuction(s.pickScene, f.camera, f.gt, f.labels, cfg_.pick), f.labels, s.scene, f.camera);
    f.pickSeconds = since(t0);
  }
  return f;
}

}  // namespace binsynth
