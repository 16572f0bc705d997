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

Command addRenderCommand(CLI::App& app, const GlobalOptions& global) {
  struct Args {
    std::string scene, out, materials;
    double depthScale = 0.1;
    bool noAmodal = false, preview = false;
    int spp = 0;
    double exposure = 0;
    bool exposureGiven = false;
  };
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
    const Scene scene = loadSceneFile(args->scene, opts, &pts, &sensor);
    if (args->spp > 0) pts.spp = args->spp;
    if (args->exposureGiven) pts.exposure = args->exposure;
    pts.seed = deriveSeed(global.seedGiven ? global.seed : 0, 0, "render");
    const Aabb3d bounds = scene.worldBounds();
    const LightSet lights(scene.lights, bounds.empty() ? Vec3d::Zero() : bounds.center());
    const TextureCache textures(scene);
    const auto t0 = std::chrono::steady_clock::now();
    EmbreeDevice device;
    EmbreeScene es(device, scene);
    const EmbreeScene shadingBvh(device, scene, BvhPrecision::Fast);
    GroundTruthOptions gto;
    gto.amodal = !args->noAmodal;
    const GroundTruth gt = renderGroundTruth(es, gto);
    const double gtSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    PathTracerStats stats;
    ImageF rgb = args->preview ? shadePreview(scene, gt) : renderRgb(shadingBvh, lights, textures, pts, gt, &stats);
    // The sensor changes only the images written (docs/sensors.md); labels stay exact.
    Rng sensorRng(deriveSeed(global.seedGiven ? global.seed : 0, 0, "sensor"));
    applyRgbSensor(sensor.rgb, rgb, sensorRng);
    SensorOutput sensorOut;
    const ImageF depth = sensor.depth.enabled ? sensorDepth(sensor.depth, scene, gt, &es, sensorRng) : ImageF();
    if (sensor.depth.enabled) sensorOut.depthMm = &depth;
    if (sensor.depth.enabled || sensor.rgb.enabled) sensorOut.record = sensorRecord(sensor);
    if (args->preview)
      spdlog::info("ground truth and preview {}x{}, {} instances, {} triangles in {:.3f} s", gt.width, gt.height, scene.instances.size(),
                   es.stats().triangles, gtSeconds);
    else
      spdlog::info("ground truth in {:.3f} s; path traced {}x{} at {} ({:.1f} samples per pixel on average) in {:.3f} s "
                   "({:.2f} Mrays/s) on {}",
                   gtSeconds, gt.width, gt.height, renderSummary(pts), double(stats.samples) / std::max(1, gt.width * gt.height), stats.seconds,
                   stats.rays / std::max(1e-9, stats.seconds) / 1e6, threadsText());
    writeRenderOutput(args->out, scene, gt, rgb, args->depthScale, !args->noAmodal, sensorOut);
    spdlog::info("wrote {}", args->out);
    return 0;
  };
  return {sub, run};
}

}  // namespace binsynth
