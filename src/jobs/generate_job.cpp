#include "jobs/generate_job.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "config/light_config.h"
#include "config/material_library.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/rng.h"
#include "dataset/bop_model_writer.h"
#include "dataset/coco_rle.h"
#include "dataset/encode.h"
#include "dataset/gt_info.h"
#include "image/image_io.h"
#include "jobs/pile_scene.h"
#include "render/embree_scene.h"
#include "render/ground_truth.h"
#include "render/light_set.h"
#include "render/path_tracer.h"
#include "render/texture.h"

namespace binsynth {
namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

bool sceneInShard(int scene, int shardIndex, int shardCount) { return scene % shardCount == shardIndex; }

namespace {

constexpr double kPi = 3.14159265358979323846;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

json rowMajor(const Mat3d& m) {
  json a = json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a.push_back(m(r, c));
  return a;
}
json vec3(const Vec3d& v) { return json::array({v.x(), v.y(), v.z()}); }

// Camera on a cap within capAngle of the vertical above the bin centre, height above the floor
// in [hMin, hMax], looking at the bin centre plus a jitter, with a random roll.
Rigid3d sampleCamera(Rng& rng, const DatasetConfig& c) {
  const double cosMax = std::cos(c.capAngleDeg * kPi / 180);
  const double cosT = 1 - rng.uniform() * (1 - cosMax), sinT = std::sqrt(std::max(0.0, 1 - cosT * cosT));
  const double phi = rng.uniform(0, 2 * kPi), h = rng.uniform(c.heightMin, c.heightMax);
  const Vec3d eye(h * sinT / cosT * std::cos(phi), h * sinT / cosT * std::sin(phi), h);
  const double jr = c.lookJitter * std::sqrt(rng.uniform()), ja = rng.uniform(0, 2 * kPi);
  const Vec3d target(jr * std::cos(ja), jr * std::sin(ja), 0);
  const double roll = rng.uniform(-c.rollMaxDeg, c.rollMaxDeg) * kPi / 180;
  const Vec3d up(std::cos(roll), std::sin(roll), 0);
  const Vec3d dir = (target - eye).normalized();
  const Vec3d upPerp = (up - dir * dir.dot(up)).norm() > 1e-6 ? up : Vec3d(0, 1, 0);
  return worldFromCamLookAt(eye, target, upPerp);
}

std::vector<Light> sampleLights(Rng& rng, const DatasetConfig& c) {
  std::vector<Light> lights;
  const int n = static_cast<int>(rng.uniformInt(c.lightCount.first, c.lightCount.second));
  for (int i = 0; i < n; ++i) {
    Light l;
    l.type = LightType::Rect;
    l.position = Vec3d(rng.uniform(-c.lightSpread, c.lightSpread), rng.uniform(-c.lightSpread, c.lightSpread),
                       rng.uniform(c.lightHeightMin, c.lightHeightMax));
    l.direction = (Vec3d::Zero() - l.position).normalized();
    l.size = Vec2d(c.lightSize, c.lightSize);
    Vec3d up(0, 1, 0);
    if (std::abs(up.dot(l.direction)) > 0.999) up = Vec3d(1, 0, 0);
    l.uAxis = up.cross(l.direction).normalized();
    l.vAxis = l.direction.cross(l.uAxis);
    l.intensity = rng.uniform(c.lightIntensityMin, c.lightIntensityMax);
    l.color = blackbodyRgb(rng.uniform(c.temperatureMin, c.temperatureMax));
    lights.push_back(l);
  }
  Light env;
  env.type = LightType::Environment;
  env.intensity = rng.uniform(c.envMin, c.envMax);
  lights.push_back(env);
  return lights;
}

Material jitter(Rng& rng, const Material& base, double albedo, double roughness) {
  Material m = base;
  const double a = rng.uniform(-albedo, albedo);
  for (int k = 0; k < 3; ++k) m.baseColor[k] = static_cast<float>(std::clamp(base.baseColor[k] + a, 0.0, 1.0));
  m.roughness = static_cast<float>(std::clamp(base.roughness + rng.uniform(-roughness, roughness), 0.02, 1.0));
  return m;
}

bool sceneComplete(const fs::path& dir) {
  for (const char* f : {"scene_camera.json", "scene_gt.json", "scene_gt_info.json", "scene_gt_coco.json"})
    if (!fs::is_regular_file(dir / f)) return false;
  return true;
}

}  // namespace

StageSeconds runGenerate(const DatasetConfig& cfg, const fs::path& outDir, const GenerateOptions& opts) {
  if (opts.shardCount < 1 || opts.shardIndex < 0 || opts.shardIndex >= opts.shardCount)
    throw InputError(fmt::format("--shard {}/{}: the index must be in [0, N)", opts.shardIndex, opts.shardCount));
  if (opts.onlyScene && (*opts.onlyScene < 0 || *opts.onlyScene >= cfg.scenes))
    throw InputError(fmt::format("--only-scene {}: the job has scenes 0..{}", *opts.onlyScene, cfg.scenes - 1));
  MaterialLibrary library(opts.materialDirs);
  const YamlNode here = YamlNode::loadString("{}", "dataset config");
  const Material partMat = library.preset(cfg.part.material, here), binMat = library.preset(cfg.binMaterial, here),
                 floorMat = library.preset(cfg.floorMaterial, here);
  PartPhysics phys;
  phys.geometry = cfg.part.collisionMesh ? collisionFromComponents(*cfg.part.collisionMesh)
                                         : buildCollisionGeometry(*cfg.part.model, cfg.part.collision, cfg.decomposition, opts.cacheDir);
  phys.friction = cfg.part.friction;
  phys.restitution = cfg.part.restitution;
  phys.density = cfg.part.density;
  if (binCapacity(phys, cfg.bin) < cfg.count.second)
    throw InputError(fmt::format("count up to {} parts does not fit in the bin (about {} fit)", cfg.count.second, binCapacity(phys, cfg.bin)));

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
                          json{{"generator", std::string("binsynth ") + BINSYNTH_VERSION}, {"visible_mask_mode", "exact"},
                               {"visible_mask_rule", "a pixel is visible for the instance its pixel-centre ray hits first (masks partition the image)"},
                               {"depth_scale", cfg.depthScale}, {"seed", cfg.seed}, {"scenes", cfg.scenes}, {"views", cfg.views}}
                                  .dump(2) + "\n");

  StageSeconds st;
  const auto jobStart = Clock::now();
  std::vector<int> todo;
  for (int k = 0; k < cfg.scenes; ++k)
    if ((!opts.onlyScene || *opts.onlyScene == k) && sceneInShard(k, opts.shardIndex, opts.shardCount)) todo.push_back(k);
  for (size_t n = 0; n < todo.size(); ++n) {
    const int k = todo[n];
    const fs::path dir = split / fmt::format("{:06d}", k);
    if (sceneComplete(dir)) {
      ++st.skipped;
      continue;
    }
    // Physics.
    auto t0 = Clock::now();
    Rng countRng(deriveSeed(cfg.seed, k, "count"));
    DropSpec spec = cfg.drop;
    spec.count = static_cast<int>(countRng.uniformInt(cfg.count.first, cfg.count.second));
    spec.seed = deriveSeed(cfg.seed, k, "drop");
    const DropResult drop = dropParts(phys, cfg.bin, spec);
    st.physics += since(t0);
    if (!drop.removed.empty()) spdlog::warn("scene {}: {} of {} parts removed after settling (see the log above)", k, drop.removed.size(), spec.count);
    // Scene: pile, jittered materials, lights.
    Scene scene = buildPileScene(cfg.part, cfg.bin, drop.worldFromModel, {partMat, binMat, floorMat}, PinholeCamera{K, Rigid3d::Identity()});
    Rng matRng(deriveSeed(cfg.seed, k, "materials"));
    for (Instance& inst : scene.instances)
      if (inst.annotated)
        for (int& m : inst.partMaterials) m = scene.addMaterial(jitter(matRng, partMat, cfg.albedoJitter, cfg.roughnessJitter));
    Rng lightRng(deriveSeed(cfg.seed, k, "lights"));
    scene.lights = sampleLights(lightRng, cfg);
    t0 = Clock::now();
    EmbreeDevice device;
    EmbreeScene es(device, scene);
    const EmbreeScene shadingBvh(device, scene, BvhPrecision::Fast);
    const LightSet lights(scene.lights);
    const TextureCache textures(scene);
    st.bvh += since(t0);
    ensureDirectory(dir / "rgb");
    ensureDirectory(dir / "depth");
    ensureDirectory(dir / "mask");
    ensureDirectory(dir / "mask_visib");
    std::vector<int> annotated;
    for (size_t i = 0; i < scene.instances.size(); ++i)
      if (scene.instances[i].annotated) annotated.push_back(static_cast<int>(i));
    json sceneCamera, sceneGt, sceneGtInfo;
    json coco = {{"info", {{"description", cfg.name + " scene " + std::to_string(k)}, {"generator", "binsynth"}}}, {"licenses", json::array()},
                 {"categories", json::array({{{"id", cfg.part.objId}, {"name", std::to_string(cfg.part.objId)}, {"supercategory", cfg.name}}})},
                 {"images", json::array()}, {"annotations", json::array()}};
    int annId = 1;
    Rng camRng(deriveSeed(cfg.seed, k, "camera"));
    const std::string ext = cfg.rgbFormat == "jpg" ? "jpg" : "png";
    for (int v = 0; v < cfg.views; ++v) {
      scene.camera.worldFromCam = sampleCamera(camRng, cfg);
      t0 = Clock::now();
      const GroundTruth gt = renderGroundTruth(es);
      st.groundTruth += since(t0);
      t0 = Clock::now();
      PathTracerSettings pts = cfg.render;
      pts.seed = deriveSeed(cfg.seed, static_cast<uint64_t>(k) * 1000 + v, "render");
      const ImageF rgb = renderPathTraced(shadingBvh, lights, textures, pts);
      st.render += since(t0);
      t0 = Clock::now();
      const std::string im = fmt::format("{:06d}", v);
      if (ext == "jpg") writeJpeg(dir / "rgb" / (im + ".jpg"), toSrgb8(rgb), cfg.jpegQuality);
      else writePng(dir / "rgb" / (im + ".png"), toSrgb8(rgb));
      writePng16(dir / "depth" / (im + ".png"), encodeDepth16(gt, cfg.depthScale));
      const Rigid3d camFromWorld = scene.camera.camFromWorld();
      sceneCamera[std::to_string(v)] = {{"cam_K", rowMajor(K.K())}, {"depth_scale", cfg.depthScale}, {"cam_R_w2c", rowMajor(camFromWorld.linear())},
                                        {"cam_t_w2c", vec3(camFromWorld.translation())}};
      json gtList = json::array(), infoList = json::array();
      const std::vector<InstanceGtInfo> infos = computeAllGtInfo(gt);
      coco["images"].push_back({{"id", v}, {"file_name", "rgb/" + im + "." + ext}, {"width", K.width}, {"height", K.height},
                                {"date_captured", ""}, {"license", 1}, {"coco_url", ""}, {"flickr_url", ""}});
      for (size_t g = 0; g < annotated.size(); ++g) {
        const int inst = annotated[g];
        const Rigid3d camFromModel = camFromWorld * scene.instances[inst].worldFromModel;
        gtList.push_back({{"obj_id", scene.instances[inst].objId}, {"cam_R_m2c", rowMajor(camFromModel.linear())},
                          {"cam_t_m2c", vec3(camFromModel.translation())}});
        const InstanceGtInfo& info = infos[inst];
        infoList.push_back({{"bbox_obj", info.bboxObj.array()}, {"bbox_visib", info.bboxVisib.array()}, {"px_count_all", info.pxCountAll},
                            {"px_count_valid", info.pxCountValid}, {"px_count_visib", info.pxCountVisib}, {"visib_fract", info.visibFract}});
        const ImageU8 full = amodalMaskImage(gt, inst), visib = visibleMaskImage(gt, inst, info);
        const std::string mname = fmt::format("{}_{:06d}.png", im, g);
        writePng(dir / "mask" / mname, full, 1);
        writePng(dir / "mask_visib" / mname, visib, 1);
        if (info.pxCountVisib > 0) {
          // Amodal in-image box with COCO's +1 convention (from the amodal rectangle only).
          int x0 = K.width, y0 = K.height, x1 = -1, y1 = -1;
          const AmodalMask& am = gt.amodal[inst];
          for (int y = std::max(0, am.y0); y < std::min(K.height, am.y0 + am.h); ++y)
            for (int x = std::max(0, am.x0); x < std::min(K.width, am.x0 + am.w); ++x)
              if (full.at(x, y)) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
          coco["annotations"].push_back({{"id", annId++}, {"image_id", v}, {"category_id", scene.instances[inst].objId}, {"iscrowd", 0},
                                         {"area", info.pxCountVisib}, {"bbox", {x0, y0, x1 - x0 + 1, y1 - y0 + 1}},
                                         {"segmentation", {{"counts", encodeRle(visib)}, {"size", {K.height, K.width}}}},
                                         {"width", K.width}, {"height", K.height}, {"ignore", info.visibFract < 0.1}});
        }
      }
      sceneGt[std::to_string(v)] = gtList;
      sceneGtInfo[std::to_string(v)] = infoList;
      st.encodeWrite += since(t0);
      ++st.images;
    }
    // The JSON files last, scene_gt_coco.json the very last: their presence marks the scene complete.
    t0 = Clock::now();
    writeTextFileAtomically(dir / "scene_camera.json", sceneCamera.dump(2) + "\n");
    writeTextFileAtomically(dir / "scene_gt.json", sceneGt.dump(2) + "\n");
    writeTextFileAtomically(dir / "scene_gt_info.json", sceneGtInfo.dump(2) + "\n");
    writeTextFileAtomically(dir / "scene_gt_coco.json", coco.dump() + "\n");
    st.encodeWrite += since(t0);
    ++st.scenes;
    const double el = since(jobStart);
    spdlog::info("scene {} done ({}/{} of this run, {} parts, {} views): {:.1f} s elapsed, ETA {:.1f} s", k, n + 1, todo.size(),
                 drop.worldFromModel.size(), cfg.views, el, el / (n + 1) * (todo.size() - n - 1));
  }
  // Dataset-level COCO over every complete scene folder present (all shards that share DIR).
  json all = {{"info", {{"description", cfg.name}, {"generator", "binsynth"}}}, {"licenses", json::array()}, {"images", json::array()},
              {"annotations", json::array()}, {"categories", json::array()}};
  int globalAnn = 1;
  for (int k = 0; k < cfg.scenes; ++k) {
    const fs::path dir = split / fmt::format("{:06d}", k);
    if (!sceneComplete(dir)) continue;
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
