// Bin physics: settle 30, 300 and 1000 parts; wall and simulated seconds, steps/s, penetration,
// removed parts; and, in the same run, the time to render one 640x480 image of each pile.
// Usage: bench_physics PART.ply [--seeds K]
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdlib>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "assets/model_loader.h"
#include "config/physics_config.h"
#include "jobs/pile_scene.h"
#include "physics/bin_drop.h"
#include "render/embree_scene.h"
#include "render/ground_truth.h"
#include "render/preview_shading.h"
#include "pile_render.h"

using namespace binsynth;

static double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PART.ply [--seeds K]\n", argv[0]);
    return 2;
  }
  int seeds = 3;
  if (std::getenv("BENCH_DEBUG")) spdlog::set_level(spdlog::level::debug);
  for (int i = 2; i + 1 < argc; i += 2)
    if (std::string(argv[i]) == "--seeds") seeds = std::atoi(argv[i + 1]);
  PartConfig part;
  part.model = std::make_shared<const Model>(loadModel(argv[1], {}));
  PartPhysics phys;
  const auto t0 = std::chrono::steady_clock::now();
  phys.geometry = buildCollisionGeometry(*part.model, CollisionMethod::Auto, {}, {});
  const double decompSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("part %s: %zu triangles, collision %s with %zu pieces (computed in %.3f s, cached on disk in normal runs)\n", argv[1],
              part.model->triangleCount(), phys.geometry.method.c_str(), phys.geometry.pieces.size(), decompSeconds);
  std::printf("%6s %8s %10s %10s %8s %9s %10s %9s %9s %9s %s\n", "parts", "bin_mm", "wall_s", "sim_s", "steps", "steps/s", "pen_pp_mm",
              "pen_bin", "removed", "render_s", "physics/render");
  struct Case { int n; Vec3d bin; };
  for (const Case& c : {Case{30, {200, 150, 80}}, Case{300, {400, 300, 120}}, Case{1000, {400, 300, 200}}}) {
    BinSpec bin;
    bin.innerSize = c.bin;
    std::vector<double> wall, simT, steps, penPP, penBin, removed, render;
    for (int s = 0; s < seeds; ++s) {
      DropSpec spec;
      spec.count = c.n;
      spec.seed = 1000 + s;
      const DropResult r = dropParts(phys, bin, spec);
      wall.push_back(r.wallSeconds);
      simT.push_back(r.simulatedSeconds);
      steps.push_back(double(r.steps));
      penPP.push_back(r.maxPenetrationParts);
      penBin.push_back(r.maxPenetrationBin);
      removed.push_back(double(r.removed.size()));
      if (s == 0) render.push_back(timePileRender(part, bin, r.worldFromModel));  // one image per size: it is the slow part
    }
    const double w = median(wall), rs = median(render);
    std::printf("%6d %8.0f %10.3f %10.2f %8.0f %9.0f %10.3f %9.3f %9.0f %9.3f %.2f\n", c.n, c.bin.x(), w, median(simT), median(steps),
                median(steps) / w, *std::max_element(penPP.begin(), penPP.end()), *std::max_element(penBin.begin(), penBin.end()),
                *std::max_element(removed.begin(), removed.end()), rs, w / rs);
  }
  std::printf("(physics: medians over %d seeds; penetration and removed: worst seed; render: first seed, %s)\n", seeds, pileRenderDescription());
  return 0;
}
