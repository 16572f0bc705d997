// binsynth render SCENE.yaml --out DIR: one image plus exact ground truth.
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>

#include "cli/commands.h"
#include "config/material_library.h"
#include "config/scene_file.h"
#include "core/atomic_file.h"
#include "dataset/encode.h"
#include "dataset/gt_info.h"
#include "image/image_io.h"
#include "render/embree_scene.h"
#include "render/ground_truth.h"
#include "render/preview_shading.h"
#include "dataset/render_output.h"

namespace binsynth {
namespace fs = std::filesystem;

Command addRenderCommand(CLI::App& app, const GlobalOptions& global) {
  struct Args {
    std::string scene, out, materials;
    double depthScale = 0.1;
    bool noAmodal = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("render", "Render one scene file: RGB plus depth, masks, normals and gt.json");
  sub->add_option("scene", args->scene, "Scene YAML file")->required();
  sub->add_option("--out", args->out, "Output folder (created if missing)")->required();
  sub->add_option("--materials", args->materials, "Extra folder of material presets (searched before the shipped ones)");
  sub->add_option("--depth-scale", args->depthScale, "mm per unit of the 16-bit depth PNG")->check(CLI::PositiveNumber);
  sub->add_flag("--no-amodal", args->noAmodal, "Skip the amodal (full) masks");

  auto run = [args, &global]() -> int {
    SceneFileOptions opts;
    if (!args->materials.empty()) opts.materialDirs.push_back(args->materials);
    opts.materialDirs.push_back(defaultMaterialsDir());
    // Everything that can fail on bad input happens before the first file is written.
    const Scene scene = loadSceneFile(args->scene, opts);
    const auto t0 = std::chrono::steady_clock::now();
    EmbreeDevice device;
    EmbreeScene es(device, scene);
    GroundTruthOptions gto;
    gto.amodal = !args->noAmodal;
    const GroundTruth gt = renderGroundTruth(es, gto);
    const ImageF rgb = shadePreview(scene, gt);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    spdlog::info("rendered {}x{}, {} instances, {} triangles in {:.3f} s", gt.width, gt.height, scene.instances.size(),
                 es.stats().triangles, seconds);
    writeRenderOutput(args->out, scene, gt, rgb, args->depthScale, !args->noAmodal);
    spdlog::info("wrote {}", args->out);
    (void)global;
    return 0;
  };
  return {sub, run};
}

}  // namespace binsynth
