// Pose-hypothesis scoring (render/pose_render.h) against one full-image render per pose, in the
// same run, on the same model, poses and observation.
// Usage: bench_score PART.ply [--poses N] [--distance MM] [--repeat R]
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <string>

#include "assets/model_loader.h"
#include "render/object_trace.h"
#include "render/pose_render.h"

#include "bench_timing.h"

using namespace binsynth;

namespace {

// The baseline: every pixel of the image traced for every pose (as a rasteriser draws the whole
// frame per hypothesis), then the same sums.
std::vector<PoseScore> fullImageScores(const EmbreeScene& es, const std::vector<Rigid3d>& poses, const PinholeIntrinsics& k,
                                       const std::vector<float>& obs, const std::vector<uint8_t>& mask, double margin) {
  std::vector<PoseScore> out(poses.size());
  tbb::parallel_for(size_t(0), poses.size(), [&](size_t i) {
    setTracingFloatMode();
    const PixelHits h = traceObjects(es, {{0, poses[i]}}, k, nullptr, true);
    PoseScore& s = out[i];
    for (size_t p = 0; p < h.t.size(); ++p) {
      if (!(h.t[p] > 0)) continue;
      ++s.silhouette;
      if (!mask[p]) continue;
      const double err = std::abs(double(obs[p]) - double(h.t[p]));
      if (err < margin) s.e += err, ++s.n;
    }
  });
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_score PART.ply [--poses N] [--distance MM] [--repeat R]\n");
    return 2;
  }
  int n = 300, repeat = 9;
  double distance = 300;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--poses")) n = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--distance")) distance = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--repeat")) repeat = std::atoi(argv[i + 1]);
  }
  PinholeIntrinsics k;
  k.width = 640, k.height = 480, k.fx = 615, k.fy = 615, k.cx = 319.5, k.cy = 239.5;
  auto model = std::make_shared<const Model>(loadModel(argv[1], {}));
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Rigid3d> poses;
  for (int i = 0; i < n; ++i) {
    Rigid3d p = Rigid3d::Identity();
    p.linear() = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
    p.translation() = Vec3d(20 * u(rng), 15 * u(rng), distance + 10 * u(rng));
    poses.push_back(p);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const PoseRenderer renderer(model);
  const double bvhSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The observation: pose 0 rendered, 1 mm noise, its silhouette as the predicted mask.
  std::vector<float> obs(static_cast<size_t>(k.width) * k.height);
  renderer.renderDepths({poses[0]}, k, obs.data());
  std::vector<uint8_t> mask(obs.size());
  for (size_t p = 0; p < obs.size(); ++p) {
    mask[p] = obs[p] > 0;
    if (obs[p] > 0) obs[p] += static_cast<float>(g(rng));
  }
  std::vector<PoseScore> fast, full;
  int64_t rays = 0;
  const double tFast = medianSeconds(repeat, [&] { fast = renderer.score(obs.data(), mask.data(), poses, k, 10.0); });
  renderer.score(obs.data(), mask.data(), poses, k, 10.0, &rays);
  Scene scene;
  scene.models.push_back(model);
  scene.addInstance("model", 0, Rigid3d::Identity(), scene.addMaterial(Material{}));
  EmbreeDevice device;
  const EmbreeScene es(device, scene);
  const double tFull = medianSeconds(std::max(1, repeat / 3), [&] { full = fullImageScores(es, poses, k, obs, mask, 10.0); });
  size_t same = 0;
  for (int i = 0; i < n; ++i) same += fast[i].n == full[i].n && std::abs(fast[i].e - full[i].e) <= 1e-9 * std::max(1.0, full[i].e);
  std::printf("model %s: %zu triangles, BVH %.1f ms (once)\n", argv[1], model->triangleCount(), bvhSeconds * 1e3);
  std::printf("%d poses at %.0f mm, 640x480, %d threads: median of %d runs\n", n, distance, tbb::this_task_arena::max_concurrency(), repeat);
  std::printf("  projected boxes (score_poses): %8.2f ms  (%.0f rays per pose)\n", tFast * 1e3, double(rays) / n);
  std::printf("  full image per pose (baseline): %8.2f ms  (%d rays per pose)\n", tFull * 1e3, k.width * k.height);
  std::printf("  ratio baseline / score_poses: %.1fx; scores equal for %zu of %d poses\n", tFull / tFast, same, n);
  return same == static_cast<size_t>(n) ? 0 : 1;
}
