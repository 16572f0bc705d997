// Raw against denoised path tracing on one view of a dataset config, exactly as `generate`
// renders it (the config's pile, materials, lights, camera and render settings): seconds per
// 640x480 image and PSNR against a high-sample reference of another seed on a centre window, at
// 8/16/32/64/128 spp raw and denoised, and at the config's own settings.
// Usage: bench_denoise_view CONFIG.yaml [--scene K] [--view V] [--ref-spp 4096] [--cache DIR]
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "config/dataset_config.h"
#include "config/material_library.h"
#include "core/heap_reuse.h"
#include "jobs/generate_job.h"
#include "render/embree_scene.h"
#include "render/ground_truth.h"
#include "render/light_set.h"
#include "render/path_tracer.h"
#include "render/render_rgb.h"
#include "render/texture.h"
#include "window_psnr.h"

using namespace binsynth;
namespace fs = std::filesystem;

namespace {

struct Timed {
  ImageF image;
  double seconds = 0, meanSpp = 0;
};

Timed render(const EmbreeScene& es, const LightSet& lights, const TextureCache& tex, const PathTracerSettings& st, const GroundTruth& gt) {
  PathTracerStats stats;
  const auto t0 = std::chrono::steady_clock::now();
  Timed t;
  t.image = renderRgb(es, lights, tex, st, gt, &stats);
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int w = st.windowW > 0 ? st.windowW : gt.width, h = st.windowW > 0 ? st.windowH : gt.height;
  t.meanSpp = double(stats.samples) / (double(w) * h);
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  binsynth::keepFreedHeapForReuse();  // the renderer's memory as `binsynth` runs it
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CONFIG.yaml [--scene K] [--view V] [--ref-spp N] [--cache DIR]\n", argv[0]);
    return 2;
  }
  int scene = -1, view = 0, refSpp = 4096;
  GenerateOptions opts;
  opts.cacheDir = fs::temp_directory_path() / "binsynth_bench_cache";
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--scene") scene = std::atoi(argv[i + 1]);
    else if (a == "--view") view = std::atoi(argv[i + 1]);
    else if (a == "--ref-spp") refSpp = std::atoi(argv[i + 1]);
    else if (a == "--cache") opts.cacheDir = argv[i + 1];
  }
  spdlog::set_level(spdlog::level::warn);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const fs::path config = argv[1];
  opts.materialDirs = {config.parent_path() / "materials", defaultMaterialsDir()};
  const DatasetConfig cfg = parseDatasetConfig(config.string(), opts.materialDirs);
  if (scene < 0) scene = cfg.firstScene;
  const Scene s = datasetViewScene(cfg, scene, view, opts);
  EmbreeDevice device;
  const EmbreeScene exact(device, s), shading(device, s, BvhPrecision::Fast);
  const GroundTruth gt = renderGroundTruth(exact, GroundTruthOptions{false});
  const LightSet lights(s.lights);
  const TextureCache tex(s);
  const int win[4] = {gt.width / 2 - 80, gt.height / 2 - 60, 160, 120};
  PathTracerSettings ref = cfg.render;
  ref.denoise.enabled = false;
  ref.spp = refSpp, ref.seed = 12345;
  ref.windowX0 = win[0], ref.windowY0 = win[1], ref.windowW = win[2], ref.windowH = win[3];
  const Timed reference = render(shading, lights, tex, ref, gt);
  std::printf("%s, scene %d view %d: %zu instances, %zu lights, %dx%d; reference %d spp on the %dx%d centre window (%.0f s)\n",
              config.string().c_str(), scene, view, s.instances.size(), s.lights.size(), gt.width, gt.height, refSpp, win[2], win[3],
              reference.seconds);
  std::printf("%-34s %8s %10s %10s\n", "render", "spp", "s/image", "PSNR dB");
  auto row = [&](const std::string& name, PathTracerSettings st) {
    st.seed = 1;
    const Timed t = render(shading, lights, tex, st, gt);
    std::printf("%-34s %8.1f %10.2f %10.2f\n", name.c_str(), t.meanSpp, t.seconds, windowPsnr(t.image, reference.image, win));
  };
  for (int spp : {8, 16, 32, 64, 128}) {
    PathTracerSettings st = cfg.render;
    st.spp = spp;
    st.denoise.enabled = false;
    row("raw " + std::to_string(spp), st);
    st.denoise = DenoiseSettings{};
    st.denoise.enabled = true;
    row("denoised " + std::to_string(spp) + " (defaults)", st);
  }
  row("the config's own render settings", cfg.render);
  return 0;
}
