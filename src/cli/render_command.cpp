// binsynth render SCENE.yaml --out DIR: one image plus exact ground truth.
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>

#include "cli/commands.h"
#include "config/render_config.h"
#include "core/threads.h"
#include "config/material_library.h"
#include "config/scene_file.h"
#include "config/sensor_config.h"
#include "core/atomic_file.h"
#include "dataset/encode.h"
#include "dataset/gt_info.h"
#include "image/image_io.h"
#include "render/embree_scene.h"
#include "render/ground_truth.h"
#include "render/preview_shading.h"
#include "core/rng.h"
#include "render/light_set.h"
#include "render/path_tracer.h"
#include "render/render_rgb.h"
#include "render/texture.h"
#include "dataset/render_output.h"

namespace binsynth {
namespace fs = std::filesystem;

namespace {

struct RenderArgs {
  std::string scene, out, materials;
  double depthScale = 0.1;
  bool noAmodal = false, preview = false;
  int spp = 0;
  double exposure = 0;
  bool exposureGiven = false;
};

// One camera's outputs (scene.camera): ground truth, its images through its sensor model, and the
// files of docs/scene-format.md in `out`. A rig's sensor s > 0 draws from streams of its own
// ("render/NAME", "sensor/NAME").
void renderSensor(const Scene& scene, const EmbreeScene& es, const EmbreeScene& shadingBvh, const LightSet& lights, const TextureCache& textures,
                  PathTracerSettings pts, const SensorSpec& spec, uint64_t seed, const std::string& tag, const RenderArgs& a, const fs::path& out) {
  pts.seed = deriveSeed(seed, 0, "render" + tag);
  const auto t0 = std::chrono::steady_clock::now();
  GroundTruthOptions gto;
  gto.amodal = !a.noAmodal;
  const GroundTruth gt = renderGroundTruth(es, gto);
  const double gtSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  PathTracerStats stats;
  const bool traced = spec.rgb || spec.gray;
  ImageF rgb = !traced ? ImageF(gt.width, gt.height, 3, 0.0f) : a.preview ? shadePreview(scene, gt) : renderRgb(shadingBvh, lights, textures, pts, gt, &stats);
  ImageF gray = spec.gray ? luminance(rgb) : ImageF();
  // The sensor changes only the images written (docs/sensors.md); labels stay exact.
  Rng sensorRng(deriveSeed(seed, 0, "sensor" + tag));
  if (spec.rgb) applyRgbSensor(spec.model.rgb, rgb, sensorRng);
  if (spec.gray) applyRgbSensor(spec.model.rgb, gray, sensorRng);
  SensorOutput sensorOut;
  const bool depthModel = spec.depth && spec.model.depth.enabled;
  const ImageF depth = depthModel ? sensorDepth(spec.model.depth, scene, gt, &es, sensorRng) : ImageF();
  if (depthModel) sensorOut.depthMm = &depth;
  if (depthModel || spec.model.rgb.enabled) sensorOut.record = sensorRecord(spec.model);
  sensorOut.writeRgb = spec.rgb;
  sensorOut.grayLinear = spec.gray ? &gray : nullptr;
  sensorOut.grayBits = spec.grayBits;
  sensorOut.sensorName = spec.name;
  const std::string who = spec.name.empty() ? "" : spec.name + ": ";
  if (a.preview || !traced)
    spdlog::info("{}ground truth{} {}x{}, {} instances, {} triangles in {:.3f} s", who, a.preview && traced ? " and preview" : "", gt.width, gt.height,
                 scene.instances.size(), es.stats().triangles, gtSeconds);
  else
    spdlog::info("{}ground truth in {:.3f} s; path traced {}x{} at {} ({:.1f} samples per pixel on average) in {:.3f} s "
                 "({:.2f} Mrays/s) on {}",
                 who, gtSeconds, gt.width, gt.height, renderSummary(pts), double(stats.samples) / std::max(1, gt.width * gt.height), stats.seconds,
                 stats.rays / std::max(1e-9, stats.seconds) / 1e6, threadsText());
  writeRenderOutput(out, scene, gt, rgb, a.depthScale, !a.noAmodal, sensorOut);
}

}  // namespace

Command addRenderCommand(CLI::App& app, const GlobalOptions& global) {
  using Args = RenderArgs;
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("render", "Render one scene file: RGB plus depth, masks, normals and gt.json");
  sub->add_option("scene", args->scene, "Scene YAML file")->required();
  sub->add_option("--out", args->out, "Output folder (created if missing)")->required()->check(nonEmptyPath());
  sub->add_option("--materials", args->materials, "Extra folder of material presets (searched before the shipped ones)");
  sub->add_option("--depth-scale", args->depthScale, "mm per unit of the 16-bit depth PNG")->check(finiteRange(1e-6, 1e6));
  sub->add_flag("--no-amodal", args->noAmodal, "Skip the amodal (full) masks");
  sub->add_flag("--preview", args->preview, "Headlight preview shading instead of the path tracer");
  sub->add_option("--spp", args->spp, "Samples per pixel (overrides the scene's render.spp)")->check(CLI::Range(1, 1 << 20));
  sub->add_option("--exposure", args->exposure, "Exposure in stops, [-30, 30] (overrides render.exposure)")->check(finiteRange(-30, 30));

  sub->get_option("--exposure")->each([args](const std::string&) { args->exposureGiven = true; });
  auto run = [args, &global]() -> int {
    SceneFileOptions opts;
    if (!args->materials.empty()) opts.materialDirs.push_back(args->materials);
    opts.materialDirs.push_back(defaultMaterialsDir());
    // Everything that can fail on bad input happens before the first file is written.
    PathTracerSettings pts;
    SensorModel sensor;
    SceneRig rig;
    Scene scene = loadSceneFile(args->scene, opts, &pts, &sensor, &rig);
    if (args->spp > 0) pts.spp = args->spp;
    if (args->exposureGiven) pts.exposure = args->exposure;
    const uint64_t seed = global.seedGiven ? global.seed : 0;
    const Aabb3d bounds = scene.worldBounds();
    const LightSet lights(scene.lights, bounds.empty() ? Vec3d::Zero() : bounds.center());
    const TextureCache textures(scene);
    EmbreeDevice device;
    const EmbreeScene es(device, scene), shadingBvh(device, scene, BvhPrecision::Fast);  // shared by a rig's sensors
    if (rig.sensors.empty()) {
      SensorSpec single;
      single.intrinsics = scene.camera.intrinsics;
      single.model = sensor;
      renderSensor(scene, es, shadingBvh, lights, textures, pts, single, seed, "", *args, args->out);
      spdlog::info("wrote {}", args->out);
      return 0;
    }
    // A rig: each sensor into OUT/NAME/, from the same BVHs (scene.camera, which they read, set per sensor).
    for (size_t i = 0; i < rig.sensors.size(); ++i) {
      scene.camera = rig.camera(i);
      renderSensor(scene, es, shadingBvh, lights, textures, pts, rig.sensors[i], seed, i == 0 ? "" : "/" + rig.sensors[i].name, *args,
                   fs::path(args->out) / rig.sensors[i].name);
    }
    spdlog::info("wrote {} ({} sensors)", args->out, rig.sensors.size());
    return 0;
  };
  return {sub, run};
}

}  // namespace binsynth
