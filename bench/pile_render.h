#pragma once
// Times rendering one 640x480 image of a settled pile the way the dataset job does: BVH build,
// ground truth and the path tracer at its default settings (64 spp, 8 bounces), a rect light
// and an environment.
#include <chrono>

#include "jobs/pile_scene.h"
#include "render/embree_scene.h"
#include "render/ground_truth.h"
#include "render/light_set.h"
#include "render/path_tracer.h"
#include "render/texture.h"

namespace binsynth {

inline const char* pileRenderDescription() { return "BVH + ground truth + path tracer at default settings (64 spp), 640x480"; }

inline double timePileRender(const PartConfig& part, const BinSpec& bin, const std::vector<Rigid3d>& poses) {
  Material m;
  Scene scene = buildPileScene({part.model, part.objId, m, {}}, poses, bin, m, m, overheadCamera(bin, 640, 480, 300));
  const Light rect = downwardRectLight(Vec3d(50, -50, 700), Vec2d(200, 200), 8);
  Light env;
  env.type = LightType::Environment;
  env.intensity = 0.2;
  scene.lights = {rect, env};
  const auto t0 = std::chrono::steady_clock::now();
  EmbreeDevice device;
  EmbreeScene es(device, scene);
  const EmbreeScene shadingBvh(device, scene, BvhPrecision::Fast);
  const GroundTruth gt = renderGroundTruth(es);
  const LightSet lights(scene.lights);
  const TextureCache tex(scene);
  const ImageF img = renderPathTraced(shadingBvh, lights, tex, PathTracerSettings{});
  (void)img;
  (void)gt;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace binsynth
