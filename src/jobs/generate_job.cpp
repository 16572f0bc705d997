#include "jobs/generate_job.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <nlohmann/json.hpp>

#include "config/material_library.h"
#include "core/atomic_file.h"
#include "core/disk_space.h"
#include "core/file_lock.h"
#include "core/error.h"
#include "core/rng.h"
#include "dataset/bop_model_writer.h"
#include "dataset/bop_scene_writer.h"
#include "dataset/bop_dataset_writer.h"
#include "dataset/camera_json.h"
#include "dataset/dataset_coco.h"
#include "dataset/encode.h"
#include "core/hash.h"
#include "config/symmetry_config.h"
#include "jobs/distractors.h"
#include "jobs/part_physics.h"
#include "jobs/pile_scene.h"
#include "config/sensor_config.h"
#include "core/progress.h"
#include "jobs/scene_randomizer.h"
#include "render/embree_scene.h"
#include "sensor/sensor_model.h"
#include "render/ground_truth.h"
#include "render/light_set.h"
#include "render/path_tracer.h"
#include "render/render_rgb.h"
#include "render/texture.h"
#include "config/render_config.h"

namespace binsynth {
namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

bool sceneInShard(int scene, int shardIndex, int shardCount) { return scene % shardCount == shardIndex; }

namespace {

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void countPile(const DropResult& drop, StageSeconds& st) {
  st.asked += drop.asked;
  st.placed += static_cast<int>(drop.worldFromModel.size());
  for (const auto& r : drop.removed) ++st.removedBy[r.reason];
  st.maxPenetration = std::max({st.maxPenetration, drop.maxPenetrationParts, drop.maxPenetrationBin});
  st.warnings += !drop.warnings.empty();
}

// Each sensor's names: the classic layout for one sensor, BOP's multi-sensor layout for a rig.
std::vector<BopLayout> configLayouts(const DatasetConfig& cfg) {
  if (!cfg.multiSensor()) return {BopLayout{}};
  std::vector<BopLayout> out;
  for (const SensorSpec& s : cfg.rig) out.push_back({s.name});
  return out;
}

std::string cameraFileText(const PinholeIntrinsics& K, double depthScale) {
  json camera = {{"cx", K.cx}, {"cy", K.cy}, {"depth_scale", depthScale}, {"fx", K.fx}, {"fy", K.fy}, {"height", K.height}, {"width", K.width}};
  addDistortionJson(K, camera);
  return camera.dump(2) + "\n";
}

// Where a sensor's depth images differ from the geometry (the validator reads it).
bool sensorDepthDiffers(const SensorSpec& s, const DatasetConfig& cfg) { return s.depth && s.model.depth.enabled && cfg.output.depth != "clean"; }

json modalitiesJson(const SensorSpec& s) {
  json m = json::array();
  for (const auto& [on, name] : {std::pair{s.rgb, "rgb"}, {s.gray, "gray"}, {s.depth, "depth"}})
    if (on) m.push_back(name);
  return m;
}

// A rig's sensors, for binsynth_dataset.json: what each writes and in which files.
json rigFields(const DatasetConfig& cfg) {
  json sensors = json::array();
  for (const SensorSpec& s : cfg.rig) {
    json e = {{"name", s.name}, {"modalities", modalitiesJson(s)}, {"width", s.intrinsics.width}, {"height", s.intrinsics.height}, {"depth_scale", s.depthScale}};
    if (s.rgb) e["rgb_format"] = s.rgbFormat;
    if (s.gray) e["gray_format"] = s.grayFormat, e["gray_bits"] = s.grayBits;
    if (s.depth) e["depth_format"] = s.depthFormat;
    if (sensorDepthDiffers(s, cfg)) e["depth_images"] = cfg.output.depth;
    sensors.push_back(e);
  }
  return sensors;
}

// What the dataset folder gets from this job: camera.json (a rig: camera_{sensor}.json each), one
// model per part type, the dataset-wide settings, and the job's record (its scenes, the config as
// written with the seed and first_scene it ran with, the content hashes of its meshes, and a hash
// over all of it).
DatasetJobContent datasetContent(const DatasetConfig& cfg) {
  DatasetJobContent c;
  std::string cameras;
  for (size_t i = 0; i < cfg.rig.size(); ++i) {
    const SensorSpec& s = cfg.rig[i];
    c.cameraFiles.push_back({configLayouts(cfg)[i].rootCamera(), cameraFileText(s.intrinsics, s.depthScale)});
    cameras += c.cameraFiles.back().second;
  }
  for (const PartType& t : cfg.parts) {
    json entry = modelInfo(*t.part.model);
    addSymmetryFields(t.symmetry, entry);
    const BopPly ply = bopPly(*t.part.model, t.appearance, t.part.objId);
    if (!ply.warning.empty()) spdlog::warn("{}: {}", t.part.model->source, ply.warning);
    c.models.push_back({t.part.objId, ply.text, entry, ply.textureName, ply.textureSource.empty() ? "" : readFileBytes(ply.textureSource)});
  }
  c.datasetFields = {{"name", cfg.name}, {"split", "train_pbr"}, {"visible_mask_mode", visibleMaskModeName(cfg.output.visibility.mode)},
                     {"visible_mask_rule", visibleMaskRuleText(cfg.output.visibility)}, {"depth_scale", cfg.output.depthScale}};
  // Where the depth differs from the geometry, say so (the validator reads it); ideal datasets
  // keep the fields they always had.
  if (cfg.multiSensor()) {
    c.datasetFields["sensors"] = rigFields(cfg);
  } else {
    if (sensorDepthDiffers(cfg.rig[0], cfg)) c.datasetFields["depth_images"] = cfg.output.depth;
    // A one-sensor rig may write other images than rgb + depth: say which.
    if (const SensorSpec& s = cfg.rig[0]; !s.rgb || s.gray || !s.depth) c.datasetFields["modalities"] = modalitiesJson(s);
  }
  json meshes = json::object();
  auto addMesh = [&](const std::shared_ptr<const Model>& m) {
    if (m) meshes[m->source] = fmt::format("{:016x}", modelContentHash(*m));
  };
  for (const PartType& t : cfg.parts) addMesh(t.part.model), addMesh(t.part.collisionMesh);
  addMesh(cfg.bin.mesh);
  for (const auto& m : cfg.distractors.meshes) addMesh(m);
  json config = cfg.configJson;
  config["seed"] = std::to_string(cfg.seed);  // as run (--seed may override the file)
  config["first_scene"] = std::to_string(cfg.firstScene);
  c.job = {{"generator", std::string("binsynth ") + BINSYNTH_VERSION}, {"first_scene", cfg.firstScene}, {"scenes", cfg.scenes}, {"views", cfg.views},
           {"seed", cfg.seed}, {"render", renderRecord(cfg.render)}, {"config", config}, {"meshes", meshes}};
  if (cfg.multiSensor()) {
    json models = json::object();
    for (const SensorSpec& s : cfg.rig) models[s.name] = sensorRecord(s.model);
    c.job["sensor_models"] = models;
  } else if (cfg.sensor.depth.enabled || cfg.sensor.rgb.enabled) {
    c.job["sensor"] = sensorRecord(cfg.sensor);
  }
  c.job["config_hash"] = fmt::format("{:016x}", fnv1a64(c.job.dump() + cameras + c.datasetFields.dump()));
  return c;
}

// A scene's files can hardly be smaller than this: a quarter byte per pixel for RGB and depth
// together, and 1.5 kB per instance and view for its two mask PNGs and JSON entries (a
// 640 x 480 view of 105 parts measured 0.7 B/px and 3.5 kB per instance), for each sensor.
uint64_t sceneBytesLowerBound(const DatasetConfig& cfg) {
  int fewest = cfg.anySharedCount() ? cfg.count.first : 0;
  for (const PartType& t : cfg.parts) fewest += t.count ? t.count->first : 0;
  double perView = 0;
  for (const SensorSpec& s : cfg.rig) perView += 0.25 * s.intrinsics.width * s.intrinsics.height + 1500.0 * fewest;
  return static_cast<uint64_t>(perView * cfg.views);
}

void checkFreeSpace(const DatasetConfig& cfg, const fs::path& outDir) {
  const std::optional<uint64_t> free = freeBytesFor(outDir);
  const uint64_t need = sceneBytesLowerBound(cfg);
  if (free && *free < need)
    throw std::runtime_error(fmt::format("{}: {:.1f} MB free, but one scene of this config needs at least {:.1f} MB (disk full?)",
                                         outDir.string(), *free / 1e6, need / 1e6));
}

BopWriteOptions writeOptions(const DatasetConfig& cfg, int sensor) {
  const SensorSpec& s = cfg.rig[sensor];
  BopWriteOptions wo;
  wo.layout = configLayouts(cfg)[sensor];
  wo.writeRgb = s.rgb, wo.writeGray = s.gray, wo.writeDepth = s.depth;
  wo.rgbFormat = s.rgbFormat;
  wo.grayFormat = s.grayFormat;
  wo.depthFormat = s.depthFormat;
  wo.jpegQuality = cfg.output.jpegQuality;
  wo.depthScale = s.depthScale;
  wo.visibility = cfg.output.visibility;
  wo.cleanDepthFolder = cfg.output.depth == "both";
  wo.datasetName = cfg.name;
  for (const PartType& t : cfg.parts) wo.categories.push_back({t.part.objId, t.name});
  return wo;
}

// A produced scene's files: scene_physics.json, then each view's images and labels (every sensor
// of the rig) as they arrive; the JSON files last, every sensor's completion marker after every
// sensor's annotations.
void writeScene(const SceneProducer& producer, ProducedScene& s, const FrameSource& frameOf, const fs::path& sceneDir, StageSeconds& st,
                Progress& progress) {
  const DatasetConfig& cfg = producer.config();
  std::vector<std::unique_ptr<BopSceneWriter>> writers;
  for (int i = 0; i < producer.sensors(); ++i) writers.push_back(std::make_unique<BopSceneWriter>(sceneDir, s.id, writeOptions(cfg, i)));
  writers[0]->addSceneFile("scene_physics.json", s.physicsRecord);
  st.sensorSeconds.resize(producer.sensors(), 0.0);
  for (int v = 0; v < cfg.views; ++v) {
    for (int i = 0; i < producer.sensors(); ++i) {
      const std::shared_ptr<const SensorFrame> f = frameOf(v, i);
      st.groundTruth += f->groundTruthSeconds;
      st.render += f->renderSeconds;
      st.sensor += f->sensorSeconds;
      st.pick += f->pickSeconds;
      const auto t0 = Clock::now();
      writers[i]->addFrame(*f);
      const double write = since(t0) + f->labelSeconds;
      st.encodeWrite += write;
      st.sensorSeconds[i] += f->groundTruthSeconds + f->renderSeconds + f->sensorSeconds + write;
    }
    ++st.images;
    progress.imageDone();
  }
  const auto t0 = Clock::now();
  for (auto& w : writers) w->writeAnnotations();
  for (auto& w : writers) w->writeCompletionMarker();
  st.encodeWrite += since(t0);
  ++st.scenes;
  progress.sceneDone(s.id, static_cast<int>(s.pile.parts.size()));
}

// Claims scene k (its lock), then makes it with `make` unless it is complete by now. Leftovers
// of a maker that died are removed first: no live process writes into a scene folder it does
// not hold. A scene that fails is removed whole.
void claimAndMake(int k, const BopDatasetWriter& out, StageSeconds& st, Progress& progress, const std::function<void(const fs::path&)>& make) {
  const fs::path dir = out.sceneDir(k);
  std::optional<FileLock> lock = out.claimScene(k);
  if (!lock) {
    ++st.claimedElsewhere;
    progress.sceneSkipped();
    return;
  }
  if (out.sceneComplete(k)) {
    ++st.skipped;
    progress.sceneSkipped();
  } else {
    removeStalePartials(dir, true);
    for (const BopLayout& l : out.layouts())
      for (const std::string& sub : l.folders()) removeStalePartials(dir / sub, true);
    try {
      make(dir);
    } catch (...) {
      // A failed scene (disk full, an I/O error) leaves nothing under a final name: its images
      // alone would look like part of a dataset. Still under the lock.
      std::error_code ignored;
      fs::remove_all(dir, ignored);
      throw;
    }
  }
}

// Physics and dressing of scene k, then its frames rendered one by one as they are written.
void makeScene(int k, const SceneProducer& producer, const fs::path& dir, StageSeconds& st, Progress& progress) {
  const std::unique_ptr<ProducedScene> s = producer.scene(k);
  st.physics += s->physicsSeconds;
  st.bvh += s->bvhSeconds;
  st.pick += s->pickSeconds;
  countPile(s->pile.drop, st);
  writeScene(producer, *s, [&](int v, int sensor) { return std::make_shared<const SensorFrame>(producer.frame(*s, v, sensor)); }, dir, st, progress);
}

// The dataset folder's root files, written (or compared with what is there) after every input
// check and a free-space check for the scenes still to make.
BopDatasetWriter openDataset(const DatasetConfig& cfg, const fs::path& outDir, const std::vector<int>& ids, bool overwrite, StageSeconds& st) {
  bool anyMissing = false;
  for (const int id : ids) anyMissing = anyMissing || !sceneComplete(outDir / "train_pbr" / fmt::format("{:06d}", id), configLayouts(cfg));
  if (anyMissing || overwrite) checkFreeSpace(cfg, outDir);
  const auto t0 = Clock::now();
  BopDatasetWriter out(outDir, datasetContent(cfg), overwrite);
  st.datasetRoot = since(t0);
  return out;
}

// The job's scene ids (first_scene + k) in this shard, or the one --only-scene names.
std::vector<int> shardScenes(const DatasetConfig& cfg, const GenerateOptions& opts) {
  std::vector<int> ids;
  for (int k = 0; k < cfg.scenes; ++k) {
    const int id = cfg.firstScene + k;
    if ((!opts.onlyScene || *opts.onlyScene == id) && sceneInShard(k, opts.shardIndex, opts.shardCount)) ids.push_back(id);
  }
  return ids;
}

}  // namespace

Scene datasetViewScene(const DatasetConfig& cfg, int k, int v, const GenerateOptions& opts) {
  const SceneProducer producer(cfg, opts.producer);
  const std::unique_ptr<ProducedScene> s = producer.scene(k);
  Scene scene = s->scene;
  scene.camera = producer.camera(*s, v);
  return scene;
}

StageSeconds runGenerate(const DatasetConfig& cfg, const fs::path& outDir, const GenerateOptions& opts) {
  if (opts.shardCount < 1 || opts.shardIndex < 0 || opts.shardIndex >= opts.shardCount)
    throw InputError(fmt::format("--shard {}/{}: the index must be in [0, N)", opts.shardIndex, opts.shardCount));
  if (opts.onlyScene && (*opts.onlyScene < cfg.firstScene || *opts.onlyScene >= cfg.firstScene + cfg.scenes))
    throw InputError(fmt::format("--only-scene {}: the job has scenes {}..{}", *opts.onlyScene, cfg.firstScene, cfg.firstScene + cfg.scenes - 1));
  const SceneProducer producer(cfg, opts.producer);
  return runGenerate(producer, outDir, opts);
}

StageSeconds runGenerate(const SceneProducer& producer, const fs::path& outDir, const GenerateOptions& opts) {
  const DatasetConfig& cfg = producer.config();
  StageSeconds st;
  st.collision = producer.assets().collisionSeconds;
  const std::vector<int> ids = shardScenes(cfg, opts);
  const BopDatasetWriter out = openDataset(cfg, outDir, ids, opts.overwrite, st);  // after every input check: nothing is written before
  std::vector<int> todo;
  for (const int id : ids) {
    if (out.sceneComplete(id)) ++st.skipped;
    else todo.push_back(id);
  }
  if (st.skipped > 0) spdlog::info("{} scenes already complete in {}: skipped", st.skipped, outDir.string());
  Progress progress(static_cast<int>(todo.size()), cfg.views, opts.progressBar);
  for (const int k : todo) claimAndMake(k, out, st, progress, [&](const fs::path& dir) { makeScene(k, producer, dir, st, progress); });
  if (st.claimedElsewhere > 0) spdlog::info("{} scenes were being made by another process: left to it", st.claimedElsewhere);
  const FinalizeResult fin = out.finalize();
  st.cocoWritten = fin.written;
  st.incomplete = fin.incomplete;
  return st;
}

StageSeconds writeProducedScene(const SceneProducer& producer, ProducedScene& scene, const fs::path& outDir, const FrameSource& frameOf, bool overwrite) {
  StageSeconds st;
  const BopDatasetWriter out = openDataset(producer.config(), outDir, {scene.id}, overwrite, st);
  Progress progress(1, producer.config().views, false);
  claimAndMake(scene.id, out, st, progress, [&](const fs::path& dir) { writeScene(producer, scene, frameOf, dir, st, progress); });
  const FinalizeResult fin = out.finalize();
  st.cocoWritten = fin.written;
  st.incomplete = fin.incomplete;
  return st;
}

}  // namespace binsynth
