#pragma once
// Times rendering one 640x480 image of a settled pile with the renderer binsynth uses for it.
#include <chrono>

#include "jobs/pile_scene.h"
#include "render/embree_scene.h"
#include "render/ground_truth.h"
#include "render/preview_shading.h"

namespace binsynth {

inline const char* pileRenderDescription() { return "BVH build + ground truth + preview shading, 640x480"; }

inline double timePileRender(const PartConfig& part, const BinSpec& bin, const std::vector<Rigid3d>& poses) {
  Material m;
  const Scene scene = buildPileScene(part, bin, poses, {m, m, m}, overheadCamera(bin, 640, 480, 300));
  const auto t0 = std::chrono::steady_clock::now();
  EmbreeDevice device;
  EmbreeScene es(device, scene);
  const GroundTruth gt = renderGroundTruth(es);
  const ImageF img = shadePreview(scene, gt);
  (void)img;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace binsynth
