// Ground-truth pass against raw Embree primary rays on the same scene, in the same run.
// Usage: bench_ground_truth PART.ply [--parts N] [--width W --height H] [--repeat R]
#include <sys/resource.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "bench_scene.h"
#include "render/ground_truth.h"

using namespace binsynth;

namespace {

double seconds(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double medianOf(int repeat, const std::function<void()>& f) {
  std::vector<double> t;
  for (int i = 0; i < repeat; ++i) t.push_back(seconds(f));
  return median(t);
}

struct Rays {
  const Scene& s;
  float org[3];
  Mat3d rot;
  explicit Rays(const Scene& sc) : s(sc), rot(sc.camera.worldFromCam.linear()) {
    const Vec3d o = sc.camera.worldFromCam.translation();
    for (int i = 0; i < 3; ++i) org[i] = float(o[i]);
  }
  void dir(int x, int y, float d[3]) const {
    const Vec3d v = rot * s.camera.intrinsics.camRayThrough(x, y);
    d[0] = float(v.x()), d[1] = float(v.y()), d[2] = float(v.z());
  }
};

// rtcIntersect1, one ray per pixel in scanline order, rows in parallel.
int64_t passIntersect1(const EmbreeScene& es) {
  const Scene& s = es.scene();
  const Rays rays(s);
  const int W = s.camera.intrinsics.width, H = s.camera.intrinsics.height;
  std::vector<int> hits(H, 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, H, 4), [&](const tbb::blocked_range<int>& r) {
    setTracingFloatMode();
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (int y = r.begin(); y != r.end(); ++y)
      for (int x = 0; x < W; ++x) {
        float d[3];
        rays.dir(x, y, d);
        RTCRayHit rh;
        initRayHit(rh, rays.org, d, 0.0f, 1e30f);
        rtcIntersect1(es.top(), &ctx, &rh);
        hits[y] += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
      }
  });
  int64_t n = 0;
  for (int h : hits) n += h;
  return n;
}

// rtcIntersect16 on 4x4 pixel blocks, coherent context, 16x16 tiles in parallel.
int64_t passPacket16(const EmbreeScene& es) {
  const Scene& s = es.scene();
  const Rays rays(s);
  const int W = s.camera.intrinsics.width, H = s.camera.intrinsics.height;
  const int tilesX = (W + 15) / 16, tilesY = (H + 15) / 16;
  std::vector<int> hits(tilesX * tilesY, 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, tilesX * tilesY), [&](const tbb::blocked_range<int>& r) {
    setTracingFloatMode();
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    for (int t = r.begin(); t != r.end(); ++t) {
      const int tx = (t % tilesX) * 16, ty = (t / tilesX) * 16;
      for (int by = ty; by < std::min(ty + 16, H); by += 4)
        for (int bx = tx; bx < std::min(tx + 16, W); bx += 4) {
          for (int j = 0; j < 16; ++j) {
            const int x = bx + (j & 3), y = by + (j >> 2);
            valid[j] = (x < W && y < H) ? -1 : 0;
            float d[3];
            rays.dir(x, y, d);
            rh.ray.org_x[j] = rays.org[0], rh.ray.org_y[j] = rays.org[1], rh.ray.org_z[j] = rays.org[2];
            rh.ray.dir_x[j] = d[0], rh.ray.dir_y[j] = d[1], rh.ray.dir_z[j] = d[2];
            rh.ray.tnear[j] = 0, rh.ray.tfar[j] = 1e30f, rh.ray.time[j] = 0, rh.ray.mask[j] = ~0u;
            rh.ray.id[j] = 0, rh.ray.flags[j] = 0;
            rh.hit.geomID[j] = rh.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
          }
          rtcIntersect16(valid, es.top(), &ctx, &rh);
          for (int j = 0; j < 16; ++j) hits[t] += valid[j] && rh.hit.geomID[j] != RTC_INVALID_GEOMETRY_ID;
        }
    }
  });
  int64_t n = 0;
  for (int h : hits) n += h;
  return n;
}

// rtcIntersect1M streams of 64 rays (4 rows x 16 columns), coherent context.
int64_t passStream64(const EmbreeScene& es) {
  const Scene& s = es.scene();
  const Rays rays(s);
  const int W = s.camera.intrinsics.width, H = s.camera.intrinsics.height;
  const int tilesX = (W + 15) / 16, tilesY = (H + 3) / 4;
  std::vector<int> hits(tilesX * tilesY, 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, tilesX * tilesY), [&](const tbb::blocked_range<int>& r) {
    setTracingFloatMode();
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    std::vector<RTCRayHit> rh(64);
    for (int t = r.begin(); t != r.end(); ++t) {
      const int tx = (t % tilesX) * 16, ty = (t / tilesX) * 4;
      unsigned m = 0;
      for (int y = ty; y < std::min(ty + 4, H); ++y)
        for (int x = tx; x < std::min(tx + 16, W); ++x) {
          float d[3];
          rays.dir(x, y, d);
          initRayHit(rh[m++], rays.org, d, 0.0f, 1e30f);
        }
      rtcIntersect1M(es.top(), &ctx, rh.data(), m, sizeof(RTCRayHit));
      for (unsigned j = 0; j < m; ++j) hits[t] += rh[j].hit.geomID != RTC_INVALID_GEOMETRY_ID;
    }
  });
  int64_t n = 0;
  for (int h : hits) n += h;
  return n;
}

double peakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PART.ply [--parts N] [--width W] [--height H] [--repeat R] [--threads T]\n", argv[0]);
    return 2;
  }
  bench::BinPileSpec spec;
  int repeat = 7, threads = 0;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const int v = std::atoi(argv[i + 1]);
    if (k == "--parts") spec.parts = v;
    else if (k == "--width") spec.width = v;
    else if (k == "--height") spec.height = v;
    else if (k == "--repeat") repeat = v;
    else if (k == "--threads") threads = v;
    else { std::fprintf(stderr, "unknown option %s\n", k.c_str()); return 2; }
  }
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    const auto part = std::make_shared<const Model>(loadModel(argv[1], {}));
    const Scene scene = bench::makeBinPileScene(part, spec);
    EmbreeDevice device;
    std::vector<double> bottom, top;
    for (int i = 0; i < repeat; ++i) {
      EmbreeScene es(device, scene);
      bottom.push_back(es.stats().bottomSeconds);
      top.push_back(es.stats().topSeconds);
    }
    EmbreeScene es(device, scene);
    const double px = double(spec.width) * spec.height;
    int64_t h1 = 0, h16 = 0, hm = 0;
    passPacket16(es);  // warm up
    const double t1 = medianOf(repeat, [&] { h1 = passIntersect1(es); });
    const double t16 = medianOf(repeat, [&] { h16 = passPacket16(es); });
    const double tm = medianOf(repeat, [&] { hm = passStream64(es); });
    GroundTruth gt;
    const double tPrim = medianOf(repeat, [&] { tracePrimary(es, gt); });
    const double tAmodal = medianOf(repeat, [&] { traceAmodal(es, {}, gt); });
    const double tGt = medianOf(repeat, [&] { gt = renderGroundTruth(es); });
    const double bestRaw = std::min({t1, t16, tm});
    std::printf("scene: %d parts x %zu triangles (+ bin), %dx%d, camera %.0f mm above the floor, %d threads, median of %d\n",
                spec.parts, part->triangleCount(), spec.width, spec.height, spec.cameraHeight,
                tbb::this_task_arena::max_concurrency(), repeat);
    std::printf("bvh build: bottom level %.2f ms, top level %.2f ms\n", 1e3 * median(bottom), 1e3 * median(top));
    std::printf("raw primary rtcIntersect1     %8.2f ms  %6.2f Mrays/s  (hits %lld)\n", 1e3 * t1, px / t1 / 1e6, (long long)h1);
    std::printf("raw primary rtcIntersect16    %8.2f ms  %6.2f Mrays/s  (hits %lld)\n", 1e3 * t16, px / t16 / 1e6, (long long)h16);
    std::printf("raw primary rtcIntersect1M/64 %8.2f ms  %6.2f Mrays/s  (hits %lld)\n", 1e3 * tm, px / tm / 1e6, (long long)hm);
    std::printf("ground truth: primary (depth, ids, normals) %.2f ms, amodal %.2f ms (%lld rays, %.2f per pixel), total %.2f ms\n",
                1e3 * tPrim, 1e3 * tAmodal, (long long)gt.amodalRays, gt.amodalRays / px, 1e3 * tGt);
    std::printf("ratio ground truth / raw primary pass: %.2fx vs rtcIntersect1, %.2fx vs rtcIntersect16, %.2fx vs the fastest raw pass (target <= 2.5x)\n",
                tGt / t1, tGt / t16, tGt / bestRaw);
    std::printf("peak memory (max RSS): %.1f MiB (target < 500 MiB at 1280x960)\n", peakRssMiB());
  });
  return 0;
}
