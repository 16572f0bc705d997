#include "jobs/generate_job.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>

#include "config/material_library.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/rng.h"
#include "dataset/bop_model_writer.h"
#include "dataset/bop_scene_writer.h"
#include "jobs/distractors.h"
#include "jobs/part_physics.h"
#include "jobs/pile_scene.h"
#include "jobs/progress.h"
#include "jobs/scene_randomizer.h"
#include "render/embree_scene.h"
#include "render/ground_truth.h"
#include "render/light_set.h"
#include "render/path_tracer.h"
#include "render/render_rgb.h"
#include "config/render_config.h"
#include "render/texture.h"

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

// What the drop did, for scene_physics.json: `binsynth validate` re-measures the overlaps from
// scene_gt and the models against it.
json scenePhysicsRecord(const DropResult& drop, int partsAsked, int partsPlaced, const DatasetConfig& cfg) {
  json removed = json::array();
  for (const auto& r : drop.removed) removed.push_back({{"spawn_index", r.spawnIndex}, {"reason", r.reason}});
  return {{"bodies_asked", drop.asked},
          {"bodies_placed", drop.worldFromModel.size()},
          {"parts_asked", partsAsked},
          {"parts_placed", partsPlaced},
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
}

}  // namespace

StageSeconds runGenerate(const DatasetConfig& cfg, const fs::path& outDir, const GenerateOptions& opts) {
  if (opts.shardCount < 1 || opts.shardIndex < 0 || opts.shardIndex >= opts.shardCount)
    throw InputError(fmt::format("--shard {}/{}: the index must be in [0, N)", opts.shardIndex, opts.shardCount));
  if (opts.onlyScene && (*opts.onlyScene < 0 || *opts.onlyScene >= cfg.scenes))
    throw InputError(fmt::format("--only-scene {}: the job has scenes 0..{}", *opts.onlyScene, cfg.scenes - 1));
  MaterialLibrary library(opts.materialDirs);
  const YamlNode here = YamlNode::loadString("{}", "dataset config");
  const Material partMat = library.preset(cfg.part.material, here), floorMat = library.preset(cfg.floorMaterial, here);
  std::vector<Material> binPresets;
  for (const std::string& name : cfg.binMaterials.empty() ? std::vector<std::string>{cfg.binMaterial} : cfg.binMaterials)
    binPresets.push_back(library.preset(name, here));
  std::vector<Material> distractorPresets;
  if (cfg.distractors.any())
    for (const std::string& name : cfg.distractors.materials) distractorPresets.push_back(library.preset(name, here));
  checkModelFitsBin(*cfg.part.model, cfg.bin);
  const auto tCollision = Clock::now();
  const PartPhysics phys = makePartPhysics(cfg.part, cfg.decomposition, opts.cacheDir);
  const double collisionSeconds = since(tCollision);
  checkDropFits({{phys, cfg.count.second}}, cfg.bin);  // before anything is written

  // Dataset root: camera.json, models/ (identical for every shard: safe to rewrite).
  const fs::path split = outDir / "train_pbr";
  ensureDirectory(split);
  ensureDirectory(outDir / "models");
  const PinholeIntrinsics& K = cfg.intrinsics;
  writeTextFileAtomically(outDir / "camera.json", json{{"cx", K.cx}, {"cy", K.cy}, {"depth_scale", cfg.depthScale}, {"fx", K.fx}, {"fy", K.fy},
                                                       {"height", K.height}, {"width", K.width}}.dump(2) + "\n");
  writeBopPly(outDir / "models" / fmt::format("obj_{:06d}.ply", cfg.part.objId), *cfg.part.model);
  writeTextFileAtomically(outDir / "models" / "models_info.json", json{{std::to_string(cfg.part.objId), modelInfo(*cfg.part.model)}}.dump(2) + "\n");
  writeTextFileAtomically(outDir / "binsynth_dataset.json",
                          json{{"generator", std::string("binsynth ") + BINSYNTH_VERSION},
                               {"visible_mask_mode", visibleMaskModeName(cfg.visibility.mode)},
                               {"visible_mask_rule", visibleMaskRuleText(cfg.visibility)},
                               {"depth_scale", cfg.depthScale}, {"seed", cfg.seed}, {"scenes", cfg.scenes}, {"views", cfg.views},
                               {"render", renderRecord(cfg.render)}}
                                  .dump(2) + "\n");

  StageSeconds st;
  st.collision = collisionSeconds;
  std::vector<int> todo;
  for (int k = 0; k < cfg.scenes; ++k)
    if ((!opts.onlyScene || *opts.onlyScene == k) && sceneInShard(k, opts.shardIndex, opts.shardCount)) {
      if (BopSceneWriter::complete(split / fmt::format("{:06d}", k))) ++st.skipped;
      else todo.push_back(k);
    }
  if (st.skipped > 0) spdlog::info("{} scenes already complete in {}: skipped", st.skipped, outDir.string());
  BopWriteOptions wo;
  wo.rgbFormat = cfg.rgbFormat;
  wo.jpegQuality = cfg.jpegQuality;
  wo.depthScale = cfg.depthScale;
  wo.visibility = cfg.visibility;
  wo.datasetName = cfg.name;
  GroundTruthOptions gto;
  gto.amodalDepth = cfg.visibility.mode == VisibleMaskMode::Bop19;
  Progress progress(static_cast<int>(todo.size()), cfg.views, opts.progressBar);
  for (const int k : todo) {
    // Physics.
    auto t0 = Clock::now();
    Rng countRng(deriveSeed(cfg.seed, k, "count"));
    DropSpec spec = cfg.drop;
    spec.count = static_cast<int>(countRng.uniformInt(cfg.count.first, cfg.count.second));
    spec.seed = deriveSeed(cfg.seed, k, "drop");
    Rng distractorRng(deriveSeed(cfg.seed, k, "distractors"));
    const std::vector<Distractor> distractors = drawDistractors(distractorRng, cfg.distractors, distractorPresets);
    std::vector<DropKind> kinds{{phys, spec.count}};
    for (const Distractor& d : distractors) kinds.push_back({d.physics, 1});
    const DropResult drop = dropMixed(kinds, cfg.bin, spec);
    std::vector<Rigid3d> partPoses;
    for (size_t i = 0; i < drop.worldFromModel.size(); ++i)
      if (drop.kind[i] == 0) partPoses.push_back(drop.worldFromModel[i]);
    st.physics += since(t0);
    countPile(drop, st);
    if (!drop.removed.empty())
      spdlog::warn("scene {}: {} of {} bodies removed after settling: {}", k, drop.removed.size(), drop.asked, removalSummary(drop.removed));
    // Scene: pile, bin and floor appearance, jittered part materials, lights.
    Rng binRng(deriveSeed(cfg.seed, k, "bin-appearance"));
    const Material binMat = drawBinMaterial(binRng, binPresets, cfg.binHueJitterDeg, cfg.binValueJitter);
    Rng floorRng(deriveSeed(cfg.seed, k, "floor"));
    const Material floor = drawFloorMaterial(floorRng, floorMat, cfg, floorPlaneSize(cfg.bin));
    Scene scene = buildPileScene(cfg.part, cfg.bin, partPoses, {partMat, binMat, floor}, PinholeCamera{K, Rigid3d::Identity()});
    for (size_t i = 0; i < drop.worldFromModel.size(); ++i) {
      if (drop.kind[i] == 0) continue;
      const Distractor& d = distractors[drop.kind[i] - 1];
      scene.models.push_back(d.model);
      const int mat = scene.addMaterial(d.material);
      scene.addInstance("distractor" + std::to_string(drop.kind[i] - 1), static_cast<int>(scene.models.size()) - 1, drop.worldFromModel[i], mat)
          .annotated = false;
    }
    Rng matRng(deriveSeed(cfg.seed, k, "materials"));
    for (Instance& inst : scene.instances)
      if (inst.annotated)
        for (int& m : inst.partMaterials) m = scene.addMaterial(jitterMaterial(matRng, partMat, cfg.albedoJitter, cfg.roughnessJitter));
    Rng lightRng(deriveSeed(cfg.seed, k, "lights"));
    scene.lights = sampleLights(lightRng, cfg);
    t0 = Clock::now();
    EmbreeDevice device;
    const EmbreeScene es(device, scene);  // watertight: ground truth
    const EmbreeScene shadingBvh(device, scene, BvhPrecision::Fast);
    const LightSet lights(scene.lights);  // the pile scene is centred on the bin floor (the origin)
    const TextureCache textures(scene);
    st.bvh += since(t0);
    BopSceneWriter writer(split / fmt::format("{:06d}", k), k, wo);
    writer.addSceneFile("scene_physics.json", scenePhysicsRecord(drop, spec.count, static_cast<int>(partPoses.size()), cfg));
    Rng camRng(deriveSeed(cfg.seed, k, "camera"));
    for (int v = 0; v < cfg.views; ++v) {
      scene.camera.worldFromCam = sampleCamera(camRng, cfg);
      t0 = Clock::now();
      const GroundTruth gt = renderGroundTruth(es, gto);
      st.groundTruth += since(t0);
      t0 = Clock::now();
      PathTracerSettings pts = cfg.render;
      pts.seed = deriveSeed(cfg.seed, static_cast<uint64_t>(k) * 1000 + v, "render");
      const ImageF rgb = renderRgb(shadingBvh, lights, textures, pts, gt);
      st.render += since(t0);
      t0 = Clock::now();
      writer.addView(v, scene, gt, rgb);
      st.encodeWrite += since(t0);
      ++st.images;
      progress.imageDone();
    }
    // The JSON files last: their presence marks the scene complete.
    t0 = Clock::now();
    writer.finish();
    st.encodeWrite += since(t0);
    ++st.scenes;
    progress.sceneDone(k, static_cast<int>(partPoses.size()));
  }
  // Dataset-level COCO over every complete scene folder present (all shards that share DIR).
  json all = {{"info", {{"description", cfg.name}, {"generator", "binsynth"}}}, {"licenses", json::array()}, {"images", json::array()},
              {"annotations", json::array()}, {"categories", json::array()}};
  int globalAnn = 1;
  for (int k = 0; k < cfg.scenes; ++k) {
    const fs::path dir = split / fmt::format("{:06d}", k);
    if (!BopSceneWriter::complete(dir)) continue;
    std::ifstream in(dir / "scene_gt_coco.json");
    const json sc = json::parse(in);
    if (all["categories"].empty()) all["categories"] = sc["categories"];
    for (json img : sc["images"]) {
      const int local = img["id"];
      img["id"] = k * 1000 + local;
      img["file_name"] = fmt::format("train_pbr/{:06d}/", k) + img["file_name"].get<std::string>();
      all["images"].push_back(img);
    }
    for (json a : sc["annotations"]) {
      a["image_id"] = k * 1000 + a["image_id"].get<int>();
      a["id"] = globalAnn++;
      all["annotations"].push_back(a);
    }
  }
  writeTextFileAtomically(outDir / "coco_annotations.json", all.dump() + "\n");
  return st;
}

}  // namespace binsynth
