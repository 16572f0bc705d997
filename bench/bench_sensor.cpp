// Camera-realism costs, side by side in one run on one bin view (issue #16's benchmark):
// the sensor stage per preset (RGB + depth, 640x480), the thin lens against the pinhole at
// equal spp, and a lens distortion against none (ground truth and path tracing).
// Usage: bench_sensor PART.ply [--parts N] [--repeat R] [--spp S]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "bench_scene.h"
#include "render/ground_truth.h"
#include "render/light_set.h"
#include "render/path_tracer.h"
#include "render/texture.h"
#include "sensor/sensor_model.h"

#include "bench_timing.h"

using namespace binsynth;

namespace {

Scene litPile(const std::shared_ptr<const Model>& part, int parts, const LensDistortion& lens) {
  bench::BinPileSpec spec;
  spec.parts = parts;
  Scene s = bench::makeBinPileScene(part, spec);
  s.camera.intrinsics.distortion = lens;
  Light env;
  env.type = LightType::Environment;
  env.intensity = 0.3;
  s.lights = {downwardRectLight(Vec3d(60, -40, 700), Vec2d(300, 300), 6), env};
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_sensor PART.ply [--parts N] [--repeat R] [--spp S]\n");
    return 2;
  }
  int parts = 300, repeat = 21, spp = 4;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--parts")) parts = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--repeat")) repeat = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--spp")) spp = std::atoi(argv[i + 1]);
  }
  const auto part = std::make_shared<const Model>(loadModel(argv[1], {}));
  const LensDistortion barrel({-0.28, 0.09, 0.001, -0.0005, 0.0, 0, 0, 0});
  const Scene scene = litPile(part, parts, {}), bent = litPile(part, parts, barrel);
  EmbreeDevice device;
  const EmbreeScene es(device, scene), esBent(device, bent);
  const EmbreeScene fast(device, scene, BvhPrecision::Fast), fastBent(device, bent, BvhPrecision::Fast);
  const GroundTruth gt = renderGroundTruth(es, GroundTruthOptions{});
  std::printf("bin view: %d parts, %dx%d, camera %.0f mm above the floor; medians of %d runs\n\n", parts, gt.width, gt.height,
              bench::BinPileSpec{}.cameraHeight, repeat);

  std::printf("sensor stage per view (target < 20 ms)\n%-20s %10s %10s %10s\n", "preset", "rgb ms", "depth ms", "total ms");
  ImageF linear(gt.width, gt.height, 3, 0.18f);
  for (const std::string& name : sensorPresetNames()) {
    const SensorModel m = sensorPreset(name);
    const double rgb = medianSeconds(repeat, [&] {
      ImageF img = linear;
      Rng rng(1);
      applyRgbSensor(m.rgb, img, rng);
    });
    const double copy = medianSeconds(repeat, [&] { ImageF img = linear; });  // the copy is not the sensor's
    const double depth = medianSeconds(repeat, [&] {
      Rng rng(2);
      sensorDepth(m.depth, scene, gt, &es, rng);
    });
    std::printf("%-20s %10.1f %10.1f %10.1f\n", name.c_str(), 1e3 * std::max(0.0, rgb - copy), 1e3 * depth, 1e3 * (std::max(0.0, rgb - copy) + depth));
  }

  const int r3 = std::max(3, repeat / 7);
  const double gtPin = medianSeconds(repeat, [&] { renderGroundTruth(es, GroundTruthOptions{}); });
  const double gtBent = medianSeconds(repeat, [&] { renderGroundTruth(esBent, GroundTruthOptions{}); });
  const LightSet lights(scene.lights);
  const TextureCache tex(scene), texBent(bent);
  PathTracerSettings pin;
  pin.spp = spp;
  PathTracerSettings lensed = pin;
  lensed.apertureMm = 2, lensed.focusDistanceMm = 300;
  const double ptPin = medianSeconds(r3, [&] { renderPathTraced(fast, lights, tex, pin); });
  const double ptDof = medianSeconds(r3, [&] { renderPathTraced(fast, lights, tex, lensed); });
  const double ptBent = medianSeconds(r3, [&] { renderPathTraced(fastBent, lights, texBent, pin); });
  std::printf("\nthin lens (2 mm aperture, focus 300 mm) vs pinhole, path traced at %d spp (medians of %d)\n", spp, r3);
  std::printf("  pinhole %.3f s, thin lens %.3f s: ratio %.3f\n", ptPin, ptDof, ptDof / ptPin);
  std::printf("\nlens distortion [-0.28, 0.09, 0.001, -0.0005, 0] vs none\n");
  std::printf("  ground truth (with amodal masks): %.1f ms vs %.1f ms: ratio %.3f\n", 1e3 * gtBent, 1e3 * gtPin, gtBent / gtPin);
  std::printf("  path traced at %d spp: %.3f s vs %.3f s: ratio %.3f\n", spp, ptBent, ptPin, ptBent / ptPin);
  return 0;
}
