// Path tracer against raw Embree incoherent rays on the same scene, in the same run; seconds
// per image at 16/64/256 spp and their PSNR against a high-sample reference (on a centre window
// to keep the reference affordable); and the light-part scene at Cycles-comparable settings.
// Usage: bench_path_tracer HEAVY_PART.ply LIGHT_PART.ply [--ref-spp 4096] [--window 160]
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "bench_scene.h"
#include "image/image_diff.h"
#include "render/ground_truth.h"
#include "render/light_set.h"
#include "render/path_tracer.h"
#include "render/sampler.h"
#include "render/sampling.h"

using namespace binsynth;

namespace {

void addLights(Scene& s) {
  const Light rect = downwardRectLight(Vec3d(60, -40, 700), Vec2d(300, 300), 6);
  Light env;
  env.type = LightType::Environment;
  env.intensity = 0.3;
  s.lights = {rect, env};
}

// Raw Embree: from every primary hit, one cosine-distributed direction (rtcIntersect1) and one
// shadow ray to a random point of the rect light (rtcOccluded1): the rays a diffuse path
// tracer casts, without any shading.
void rawIncoherent(const EmbreeScene& es, const GroundTruth& gt, double& closestRate, double& shadowRate) {
  const Scene& s = es.scene();
  const PinholeIntrinsics& k = s.camera.intrinsics;
  const Mat3d rot = s.camera.worldFromCam.linear();
  const Vec3d org = s.camera.worldFromCam.translation();
  std::vector<std::array<float, 6>> closest, shadow;  // origin + direction
  for (int y = 0; y < gt.height; ++y)
    for (int x = 0; x < gt.width; ++x) {
      const size_t p = gt.index(x, y);
      if (gt.depth[p] <= 0) continue;
      const Vec3d pw = org + rot * (k.camRayThrough(x, y) * gt.depth[p]);
      const Vec3d n = rot * gt.normal[p].cast<double>();
      PixelSampler sm(99, uint32_t(p), 0);
      const Vec3d d = Frame(n).toWorld(sampleCosineHemisphere(sm.next2D()));
      const Vec3d o = pw + 1e-3 * n;
      closest.push_back({float(o.x()), float(o.y()), float(o.z()), float(d.x()), float(d.y()), float(d.z())});
      const Vec2d u = sm.next2D();
      const Vec3d lp = s.lights[0].position + (u.x() - 0.5) * 300 * Vec3d::UnitX() + (u.y() - 0.5) * 300 * Vec3d::UnitY();
      const Vec3d ld = (lp - o);
      shadow.push_back({float(o.x()), float(o.y()), float(o.z()), float(ld.x()), float(ld.y()), float(ld.z())});
    }
  auto run = [&](const std::vector<std::array<float, 6>>& rays, bool occl) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int rep = 0; rep < 4; ++rep)
      tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
        setTracingFloatMode();
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        for (size_t i = r.begin(); i != r.end(); ++i) {
          const auto& a = rays[i];
          if (occl) {
            RTCRay ray;
            ray.org_x = a[0], ray.org_y = a[1], ray.org_z = a[2], ray.dir_x = a[3], ray.dir_y = a[4], ray.dir_z = a[5];
            ray.tnear = 0, ray.tfar = 0.9999f, ray.time = 0, ray.mask = ~0u, ray.id = 0, ray.flags = 0;
            rtcOccluded1(es.top(), &ctx, &ray);
          } else {
            RTCRayHit rh;
            const float o[3] = {a[0], a[1], a[2]}, d[3] = {a[3], a[4], a[5]};
            initRayHit(rh, o, d, 0.0f, 1e30f);
            rtcIntersect1(es.top(), &ctx, &rh);
          }
        }
      });
    return 4.0 * rays.size() / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  closestRate = run(closest, false);
  shadowRate = run(shadow, true);
}

// A bench pile of one part file, lit, with everything the path tracer needs. Members in
// dependency order: the Embree scene refers to `scene`.
struct LitPile {
  std::shared_ptr<const Model> part;
  bench::BinPileSpec spec;
  Scene scene;
  EmbreeDevice device;
  EmbreeScene es;
  LightSet lights;
  TextureCache tex;
  explicit LitPile(const char* file)
      : part(std::make_shared<const Model>(loadModel(file, {}))),
        scene(withLights(bench::makeBinPileScene(part, spec))),
        es(device, scene, BvhPrecision::Fast),
        lights(scene.lights),
        tex(scene) {}
  static Scene withLights(Scene s) {
    addLights(s);
    return s;
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s HEAVY_PART.ply LIGHT_PART.ply [--ref-spp N] [--window W]\n", argv[0]);
    return 2;
  }
  int refSpp = 4096, window = 160;
  bool heavy = true;
  for (int i = 3; i + 1 < argc; i += 2) {
    if (std::string(argv[i]) == "--only" && std::string(argv[i + 1]) == "light") heavy = false;
    if (std::string(argv[i]) == "--ref-spp") refSpp = std::atoi(argv[i + 1]);
    if (std::string(argv[i]) == "--window") window = std::atoi(argv[i + 1]);
  }
  if (heavy) {
    const LitPile pile(argv[1]);
    const auto& [part, spec, scene, device, es, lights, tex] = pile;
    GroundTruth gt;
    tracePrimary(es, gt);
    double rawClosest, rawShadow;
    rawIncoherent(es, gt, rawClosest, rawShadow);
    const double rawMix = 2.0 / (1.0 / rawClosest + 1.0 / rawShadow);  // one closest + one shadow ray per bounce
    std::printf("heavy scene: %d parts x %zu triangles in a bin, 640x480, rect light + environment, %d threads\n", spec.parts,
                part->triangleCount(), tbb::this_task_arena::max_concurrency());
    std::printf("raw Embree incoherent: closest-hit %.2f Mrays/s, shadow %.2f Mrays/s, 1:1 mix %.2f Mrays/s\n", rawClosest / 1e6,
                rawShadow / 1e6, rawMix / 1e6);
    PathTracerSettings ref;
    ref.spp = refSpp;
    ref.windowX0 = (640 - window) / 2;
    ref.windowY0 = (480 - window * 3 / 4) / 2;
    ref.windowW = window;
    ref.windowH = window * 3 / 4;
    PathTracerStats refStats;
    const ImageF refImg = renderPathTraced(es, lights, tex, ref, &refStats);
    std::printf("reference: %d spp on a %dx%d centre window in %.1f s\n", refSpp, ref.windowW, ref.windowH, refStats.seconds);
    std::printf("%6s %10s %12s %14s %10s\n", "spp", "s/image", "Mrays/s", "vs raw mix", "PSNR dB");
    for (int spp : {16, 64, 256}) {
      PathTracerSettings st;
      st.spp = spp;
      PathTracerStats stats;
      renderPathTraced(es, lights, tex, st, &stats);
      PathTracerSettings win = ref;
      win.spp = spp;
      win.seed = 12345;  // independent of the reference's samples
      const ImageF w = renderPathTraced(es, lights, tex, win);
      const DiffStats d = diffImages(w, refImg, 1.0, 1.0, nullptr, 1.0);
      const double rate = stats.rays / stats.seconds;
      std::printf("%6d %10.2f %12.2f %13.0f%% %10.2f\n", spp, stats.seconds, rate / 1e6, 100 * rate / rawMix, d.psnr);
    }
  }
  {
    const LitPile pile(argv[2]);
    const auto& [part, spec, scene, device, es, lights, tex] = pile;
    PathTracerSettings st;
    st.spp = 64;
    st.maxBounces = 3;
    st.maxGlossyBounces = 0;  // Cycles as BlenderProc runs it: max 3 bounces, no glossy bounces
    std::vector<double> t;
    PathTracerStats stats;
    for (int i = 0; i < 3; ++i) {
      renderPathTraced(es, lights, tex, st, &stats);
      t.push_back(stats.seconds);
    }
    std::sort(t.begin(), t.end());
    GroundTruth gt;
    tracePrimary(es, gt);
    double rawClosest, rawShadow;
    rawIncoherent(es, gt, rawClosest, rawShadow);
    const double rawMix = 2.0 / (1.0 / rawClosest + 1.0 / rawShadow);
    std::printf("light part raw Embree incoherent: closest-hit %.2f, shadow %.2f, mix %.2f Mrays/s; path tracer %.0f%% of the mix\n",
                rawClosest / 1e6, rawShadow / 1e6, rawMix / 1e6, 100 * stats.rays / stats.seconds / rawMix);
    std::printf("light part: %d parts x %zu triangles, 640x480, 64 spp, max 3 bounces, 0 glossy: %.2f s median of 3 (%.2f Mrays/s); "
                "target < 12 s, BlenderProc/Cycles ~25 s\n",
                spec.parts, part->triangleCount(), t[1], stats.rays / stats.seconds / 1e6);
    // Adaptive sampling (Cycles' threshold 0.01, as BlenderProc renders) against fixed sampling:
    // time and PSNR on a centre window against an independent reference.
    PathTracerSettings ref = st;
    ref.spp = refSpp / 4;
    ref.seed = 12345;
    ref.windowX0 = 160, ref.windowY0 = 120, ref.windowW = 320, ref.windowH = 240;
    const ImageF refImg = renderPathTraced(es, lights, tex, ref);
    PathTracerSettings win = ref;
    win.seed = 0;
    for (double threshold : {0.0, 0.01}) {
      win.spp = 64;
      win.noiseThreshold = threshold;
      PathTracerStats ws;
      const ImageF w = renderPathTraced(es, lights, tex, win, &ws);
      std::printf("light part, 320x240 centre window, 64 spp, noise threshold %.2f: %.2f s, %.1f samples/pixel, PSNR %.2f dB vs %d spp\n",
                  threshold, ws.seconds, double(ws.samples) / (320 * 240), diffImages(w, refImg, 1.0, 1.0, nullptr, 1.0).psnr, ref.spp);
    }
  }
  return 0;
}
