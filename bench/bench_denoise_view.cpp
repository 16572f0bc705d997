// Raw against denoised path tracing on one view of a dataset config, exactly as `generate`
// renders it (the config's pile, materials, lights, camera and render settings): seconds per
// 640x480 image and PSNR against a high-sample reference of another seed on a centre window, at
// 8/16/32/64/128 spp raw and denoised, and at the config's own settings.
// --tune N: instead, one N-spp render (raw, with the denoiser's extra samples) denoised with 0-3
// first-order passes, then with a grid of colour weights, as bench_vs_cycles --tune does on its
// scenes.
// --spp a,b,...: the sample counts instead of 8,16,32,64,128.
// --out DIR: also writes the reference window, every image (EXR) and the visible instance ids
// (ids.exr, -1 = none), for error maps.
// --seed N: the seed of the raw and denoised renders (1; the reference's is 12345).
// Usage: bench_denoise_view CONFIG.yaml [--scene K] [--view V] [--ref-spp 4096] [--cache DIR] [--tune N] [--spp a,b]
//        [--out DIR] [--seed N]
#include <spdlog/spdlog.h>

#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "config/dataset_config.h"
#include "config/material_library.h"
#include "core/heap_reuse.h"
#include "image/image_io.h"
#include "jobs/generate_job.h"
#include "render/denoiser.h"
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

// The grid of --tune on one noisy render: the first-order passes, then the colour sigma and its
// sample count.
void tune(const EmbreeScene& es, const LightSet& lights, const TextureCache& tex, PathTracerSettings st, const GroundTruth& gt, const ImageF& ref,
          const int* win) {
  st.denoise = DenoiseSettings{};
  st.denoise.enabled = true;  // the tracer's extra samples
  PixelFeatures f;
  f.layerIds = gt.instance;
  const ImageF noisy = renderPathTraced(es, lights, tex, st, nullptr, &f);
  std::printf("%d spp, before the filter: %.2f dB\n", st.spp, windowPsnr(noisy, ref, win));
  for (int firstOrder : {0, 1, 2, 3}) {
    DenoiseSettings d = st.denoise;
    d.firstOrderPasses = firstOrder;
    std::printf("%d spp first_order_passes %d: %.2f dB\n", st.spp, firstOrder, windowPsnr(denoiseImage(noisy, f, gt.instance, d), ref, win));
  }
  for (double samples : {0.0, 8.0, 16.0, 24.0, 32.0, 48.0, 64.0, 96.0, 128.0, 192.0})
    for (double color : {1.0, 1.3, 1.6}) {
      DenoiseSettings d = st.denoise;
      d.colorSigma = color, d.colorSigmaSamples = samples, d.colorSigmaSamplesPerSpp = 0;  // m itself, whatever the spp
      std::printf("%d spp color_sigma_samples %.0f color_sigma %.1f: %.2f dB\n", st.spp, samples, color,
                  windowPsnr(denoiseImage(noisy, f, gt.instance, d), ref, win));
    }
}

}  // namespace

int main(int argc, char** argv) {
  binsynth::keepFreedHeapForReuse();  // the renderer's memory as `binsynth` runs it
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CONFIG.yaml [--scene K] [--view V] [--ref-spp N] [--cache DIR] [--tune N] [--spp a,b] [--out DIR] [--seed N]\n", argv[0]);
    return 2;
  }
  int scene = -1, view = 0, refSpp = 4096, tuneSpp = 0;
  uint64_t seed = 1;
  fs::path out;
  std::vector<int> sweep{8, 16, 32, 64, 128};
  std::string item;
  GenerateOptions opts;
  opts.producer.cacheDir = fs::temp_directory_path() / "binsynth_bench_cache";
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--scene") scene = std::atoi(argv[i + 1]);
    else if (a == "--view") view = std::atoi(argv[i + 1]);
    else if (a == "--ref-spp") refSpp = std::atoi(argv[i + 1]);
    else if (a == "--cache") opts.producer.cacheDir = argv[i + 1];
    else if (a == "--tune") tuneSpp = std::atoi(argv[i + 1]);
    else if (a == "--out") out = argv[i + 1];
    else if (a == "--seed") seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (a == "--spp") {
      sweep.clear();
      for (std::stringstream list(argv[i + 1]); std::getline(list, item, ',');) sweep.push_back(std::atoi(item.c_str()));
    }
  }
  spdlog::set_level(spdlog::level::warn);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const fs::path config = argv[1];
  opts.producer.materialDirs = configMaterialDirs(config);
  const DatasetConfig cfg = parseDatasetConfig(config.string(), opts.producer.materialDirs);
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
  if (tuneSpp > 0) {
    PathTracerSettings st = cfg.render;
    st.spp = tuneSpp;
    st.seed = seed;
    tune(shading, lights, tex, st, gt, reference.image, win);
    return 0;
  }
  std::printf("%-34s %8s %10s %10s\n", "render", "spp", "s/image", "PSNR dB");
  if (!out.empty()) {
    fs::create_directories(out);
    writeExr(out / "reference.exr", reference.image);
    ImageF ids(gt.width, gt.height, 1);
    for (size_t i = 0; i < ids.pixels.size(); ++i) ids.pixels[i] = float(gt.instance[i]);
    writeExr(out / "ids.exr", ids);
  }
  auto row = [&](const std::string& name, PathTracerSettings st) {
    st.seed = seed;
    const Timed t = render(shading, lights, tex, st, gt);
    std::printf("%-34s %8.1f %10.2f %10.2f\n", name.c_str(), t.meanSpp, t.seconds, windowPsnr(t.image, reference.image, win));
    if (!out.empty()) {
      std::string file = name.substr(0, name.find(" ("));
      for (char& ch : file) ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
      writeExr(out / (file + ".exr"), t.image);
    }
  };
  for (int spp : sweep) {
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
