// Bin physics: settle 30, 300 and 1000 parts; decomposition time and coverage, wall and
// simulated seconds, steps/s, render-mesh penetration (max and p99 over close pairs), removed
// parts; and, in the same run, the time to render one 640x480 image of each pile.
// Usage: bench_physics PART.ply [--seeds K] [--no-render] [--counts 1|2|3] [--max-excess MM] [--max-vertices N] [--time-step S]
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
  bool renderToo = true;
  DecompositionParams params;
  int counts = 3;  // 30, 300, 1000: how many of them
  double timeStep = SimulationParams{}.timeStep;
  spdlog::set_level(std::getenv("BENCH_DEBUG") ? spdlog::level::debug : spdlog::level::warn);
  for (int i = 2; i < argc; ++i) {
    if (std::string(argv[i]) == "--seeds" && i + 1 < argc) seeds = std::atoi(argv[++i]);
    if (std::string(argv[i]) == "--no-render") renderToo = false;
    if (std::string(argv[i]) == "--max-excess" && i + 1 < argc) params.patches.maxExcess = std::atof(argv[++i]);
    if (std::string(argv[i]) == "--max-vertices" && i + 1 < argc) params.patches.maxHullVertices = std::atoi(argv[++i]);
    if (std::string(argv[i]) == "--counts" && i + 1 < argc) counts = std::atoi(argv[++i]);
    if (std::string(argv[i]) == "--time-step" && i + 1 < argc) timeStep = std::atof(argv[++i]);
  }
  PartConfig part;
  part.model = std::make_shared<const Model>(loadModel(argv[1], {}));
  PartPhysics phys;
  const auto t0 = std::chrono::steady_clock::now();
  phys.surface = makePartSurface(*part.model);
  const double surfaceSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  phys.geometry = buildCollisionGeometry(*part.model, *phys.surface, CollisionMethod::Auto, params, {});
  const CollisionGeometry& g = phys.geometry;
  std::printf("part %s: %zu triangles, mesh/hull volume %.2f, collision %s with %zu pieces in %.3f s (+ %.3f s surface BVH and %zu samples; "
              "cached on disk in normal runs); surface outside the pieces: %.4f %% beyond %.1f mm, worst %.4f mm\n",
              argv[1], part.model->triangleCount(), g.meshVolume / g.hullVolume, g.method.c_str(), g.pieces.size(), g.seconds, surfaceSeconds,
              phys.surface->samples.size(), 100.0 * g.coverage.outsideShare(), g.coverage.tolerance, g.coverage.worst);
  std::printf("%6s %8s %10s %8s %10s %8s %9s %10s %10s %9s %9s %9s %s\n", "parts", "bin_mm", "wall_s", "check_s", "sim_s", "steps", "steps/s", "pen_max_mm",
              "pen_p99_mm", "pen_bin", "removed", "render_s", "physics/render");
  struct Case { int n; Vec3d bin; };
  const std::vector<Case> cases{Case{30, {200, 150, 80}}, Case{300, {400, 300, 120}}, Case{1000, {400, 300, 200}}};
  for (const Case& c : std::vector<Case>(cases.begin(), cases.begin() + std::clamp(counts, 1, 3))) {
    BinSpec bin;
    bin.innerSize = c.bin;
    std::vector<double> wall, check, simT, steps, penPP, penP99, penBin, removed, render;
    for (int s = 0; s < seeds; ++s) {
      DropSpec spec;
      spec.count = c.n;
      spec.seed = 1000 + s;
      spec.sim.timeStep = timeStep;
      const DropResult r = dropParts(phys, bin, spec);
      wall.push_back(r.wallSeconds);
      check.push_back(r.checkSeconds);
      simT.push_back(r.simulatedSeconds);
      steps.push_back(double(r.steps));
      penPP.push_back(r.maxPenetrationParts);
      penP99.push_back(r.p99PenetrationParts);
      penBin.push_back(r.maxPenetrationBin);
      removed.push_back(double(r.removed.size()));
      if (s == 0 && renderToo) render.push_back(timePileRender(part, bin, r.worldFromModel));  // one image per size: it is the slow part
    }
    const double w = median(wall), rs = renderToo ? median(render) : 0.0;
    std::printf("%6d %8.0f %10.3f %8.3f %10.2f %8.0f %9.0f %10.3f %10.3f %9.3f %9.0f %9.3f %.2f\n", c.n, c.bin.x(), w, median(check), median(simT), median(steps),
                median(steps) / w, *std::max_element(penPP.begin(), penPP.end()), *std::max_element(penP99.begin(), penP99.end()),
                *std::max_element(penBin.begin(), penBin.end()), *std::max_element(removed.begin(), removed.end()), rs, rs > 0 ? w / rs : 0.0);
  }
  std::printf("(physics: medians over %d seeds, wall includes the render-mesh check; penetration and removed: worst seed; render: first seed, %s)\n",
              seeds, pileRenderDescription());
  return 0;
}
