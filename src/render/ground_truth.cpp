#include "render/ground_truth.h"

#include "render/screen_bounds.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace binsynth {

namespace {

constexpr int kTile = 16;  // 16x16 pixels = 16 packets of 4x4 rays per task

struct CameraRays {
  Mat3d worldFromCamRot;
  float org[3];
  const PinholeIntrinsics* k;
  // False when a lens distortion leaves (u, v) without a ray (canvas points beyond its one-to-one region).
  bool dir(double u, double v, float out[3], Vec3d& c) const {
    const bool ok = k->rayInDomain(u, v, c);
    const Vec3d d = worldFromCamRot * c;
    out[0] = static_cast<float>(d.x());
    out[1] = static_cast<float>(d.y());
    out[2] = static_cast<float>(d.z());
    return ok;
  }
};

}  // namespace

void tracePrimary(const EmbreeScene& es, GroundTruth& gt) {
  const Scene& scene = es.scene();
  const PinholeIntrinsics& k = scene.camera.intrinsics;
  const int W = k.width, H = k.height;
  gt.width = W;
  gt.height = H;
  const size_t n = static_cast<size_t>(W) * H;
  gt.depth.assign(n, 0.0f);
  gt.instance.assign(n, -1);
  gt.part.assign(n, -1);
  gt.normal.assign(n, Vec3f::Zero());
  if (k.distortion.any()) gt.rayXY.assign(n, Vec2f::Zero());
  else gt.rayXY.clear();

  CameraRays cam;
  cam.worldFromCamRot = scene.camera.worldFromCam.linear();
  const Vec3d o = scene.camera.worldFromCam.translation();
  for (int i = 0; i < 3; ++i) cam.org[i] = static_cast<float>(o[i]);
  cam.k = &k;

  // camFromModel rotations, to bring interpolated model normals into the camera frame.
  const Rigid3d camFromWorld = scene.camera.camFromWorld();
  std::vector<Eigen::Matrix3f> camFromModelRot(scene.instances.size());
  for (size_t i = 0; i < scene.instances.size(); ++i)
    camFromModelRot[i] = (camFromWorld.linear() * scene.instances[i].worldFromModel.linear()).cast<float>();

  const int tilesX = (W + kTile - 1) / kTile, tilesY = (H + kTile - 1) / kTile;
  tbb::parallel_for(tbb::blocked_range<int>(0, tilesX * tilesY), [&](const tbb::blocked_range<int>& range) {
    setTracingFloatMode();
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 rh;
    Valid16 valid;
    Vec3d camRays[16];  // camera-frame directions (z = 1)
    for (int tile = range.begin(); tile != range.end(); ++tile) {
      const int tx0 = (tile % tilesX) * kTile, ty0 = (tile / tilesX) * kTile;
      for (int by = ty0; by < std::min(ty0 + kTile, H); by += 4) {
        for (int bx = tx0; bx < std::min(tx0 + kTile, W); bx += 4) {
          for (int j = 0; j < 16; ++j) {
            const int x = bx + (j & 3), y = by + (j >> 2);
            float d[3];
            const bool hasRay = cam.dir(x, y, d, camRays[j]);
            valid.v[j] = (x < W && y < H && hasRay) ? -1 : 0;
            if (valid.v[j] && !gt.rayXY.empty()) gt.rayXY[gt.index(x, y)] = camRays[j].head<2>().cast<float>();
            initRayHitLane(rh, j, cam.org, d);
          }
          rtcIntersect16(valid.v, es.top(), &ctx, &rh);
          for (int j = 0; j < 16; ++j) {
            if (!valid.v[j] || rh.hit.geomID[j] == RTC_INVALID_GEOMETRY_ID) continue;
            const int x = bx + (j & 3), y = by + (j >> 2);
            const size_t p = gt.index(x, y);
            const unsigned inst = rh.hit.instID[0][j];
            const unsigned partIdx = rh.hit.geomID[j];
            const Instance& instance = scene.instances[inst];
            const TriangleMesh& mesh = scene.models[instance.modelIndex]->parts[partIdx].mesh;
            const auto& tri = mesh.triangles[rh.hit.primID[j]];
            const float u = rh.hit.u[j], v = rh.hit.v[j];
            Vec3f nModel = (1.0f - u - v) * mesh.normals[tri[0]] + u * mesh.normals[tri[1]] + v * mesh.normals[tri[2]];
            if (!(nModel.squaredNorm() > 1e-20f)) nModel = Vec3f(rh.hit.Ng_x[j], rh.hit.Ng_y[j], rh.hit.Ng_z[j]);
            Vec3f nCam = (camFromModelRot[inst] * nModel).normalized();
            const Vec3f dirCam = camRays[j].cast<float>();
            if (nCam.dot(dirCam) > 0) nCam = -nCam;
            gt.depth[p] = rh.ray.tfar[j];  // direction has z = 1 in the camera frame: t is z
            gt.instance[p] = static_cast<int32_t>(inst);
            gt.part[p] = static_cast<int16_t>(partIdx);
            gt.normal[p] = nCam;
          }
        }
      }
    }
  });
}

// `visibleIds` (the primary pass's instance map) lets pixels where the instance is visible
// skip their ray: they are covered by definition. Null traces every pixel.
static void traceInstanceAmodal(const EmbreeScene& es, int instIndex, const GroundTruth& primary, const GroundTruthOptions& options,
                                AmodalMask& mask) {
  const GroundTruth* visibleIds = options.unionVisible ? &primary : nullptr;
  const Scene& scene = es.scene();
  const Instance& inst = scene.instances[instIndex];
  const PinholeIntrinsics& k = scene.camera.intrinsics;
  const Rigid3d camFromModel = scene.camera.camFromWorld() * inst.worldFromModel;
  const Aabb3d& box = es.modelBounds(inst.modelIndex);
  int x0, y0, x1, y1;
  mask = AmodalMask{};
  if (!projectedRect(box, camFromModel, k, -k.width, -k.height, 2 * k.width - 1, 2 * k.height - 1, x0, y0, x1, y1)) return;
  mask.x0 = x0;
  mask.y0 = y0;
  mask.w = x1 - x0 + 1;
  mask.h = y1 - y0 + 1;
  mask.covered.assign(static_cast<size_t>(mask.w) * mask.h, 0);
  if (options.amodalDepth) mask.depth.assign(mask.covered.size(), 0.0f);
  // When the whole box is in front of the camera its silhouette lies inside the convex hull of
  // the projected corners: only 4x4 blocks overlapping that hull (plus a pixel) are traced.
  const Polygon2 hull = projectedHull(box, camFromModel, k);
  const bool useHull = !hull.empty();
  // Rays in the model's own frame against its own BVH: nothing else can occlude.
  const Rigid3d modelFromCam = camFromModel.inverse(Eigen::Isometry);
  const Mat3d rot = modelFromCam.linear();
  const Vec3d o = modelFromCam.translation();
  const float org[3] = {float(o.x()), float(o.y()), float(o.z())};
  RTCScene blas = es.model(inst.modelIndex);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 rh;
  RTCRay16& ray = rh.ray;
  Valid16 valid;
  int64_t traced = 0;
  const auto inImage = [&](int x, int y) { return x >= 0 && y >= 0 && x < primary.width && y < primary.height; };
  for (int by = 0; by < mask.h; by += 4) {
    int bxStart = 0, bxEnd = mask.w;
    if (useHull) {
      double xmin, xmax;
      const double ya = y0 + by - 1.0, yb = y0 + by + 4.0;  // the band's rows, a pixel of margin
      if (!bandSpan(hull, ya, yb, xmin, xmax)) continue;
      bxStart = std::max(0, (static_cast<int>(std::floor(xmin - 1.0)) - x0) / 4 * 4);
      bxEnd = std::min(mask.w, static_cast<int>(std::ceil(xmax + 1.0)) - x0 + 1);
    }
    for (int bx = bxStart; bx < bxEnd; bx += 4) {
      int active = 0;
      bool needDepth = false;
      for (int j = 0; j < 16; ++j) {
        const int lx = bx + (j & 3), ly = by + (j >> 2);
        const int x = x0 + lx, y = y0 + ly;
        Vec3d ray;
        const bool hasRay = k.rayInDomain(x, y, ray);  // a distortion may leave canvas points without a ray
        valid.v[j] = (lx < mask.w && ly < mask.h && hasRay) ? -1 : 0;
        if (valid.v[j] && visibleIds && inImage(x, y) && visibleIds->instance[visibleIds->index(x, y)] == instIndex) {
          const size_t m = static_cast<size_t>(ly) * mask.w + lx;
          mask.covered[m] = 1;
          if (options.amodalDepth) mask.depth[m] = visibleIds->depth[visibleIds->index(x, y)];  // the first hit is this instance
          valid.v[j] = 0;
        }
        active += valid.v[j] != 0;
        needDepth |= options.amodalDepth && valid.v[j] && inImage(x, y);
        const Vec3d d = rot * ray;
        const float dir[3] = {float(d.x()), float(d.y()), float(d.z())};
        initRayHitLane(rh, j, org, dir);
      }
      if (active == 0) continue;
      traced += active;
      if (needDepth) {
        // Closest hits: the direction has z = 1 in the camera frame (rotation keeps lengths), so t is z.
        rtcIntersect16(valid.v, blas, &ctx, &rh);
        for (int j = 0; j < 16; ++j) {
          if (!valid.v[j] || rh.hit.geomID[j] == RTC_INVALID_GEOMETRY_ID) continue;
          const int lx = bx + (j & 3), ly = by + (j >> 2);
          const size_t m = static_cast<size_t>(ly) * mask.w + lx;
          mask.covered[m] = 1;
          if (inImage(x0 + lx, y0 + ly)) mask.depth[m] = rh.ray.tfar[j];
        }
        continue;
      }
      rtcOccluded16(valid.v, blas, &ctx, &ray);
      for (int j = 0; j < 16; ++j) {
        if (!valid.v[j] || ray.tfar[j] != -std::numeric_limits<float>::infinity()) continue;
        const int lx = bx + (j & 3), ly = by + (j >> 2);
        mask.covered[static_cast<size_t>(ly) * mask.w + lx] = 1;
      }
    }
  }
  mask.raysTraced = traced;
}

void traceAmodal(const EmbreeScene& es, const GroundTruthOptions& options, GroundTruth& gt) {
  const Scene& scene = es.scene();
  const int n = static_cast<int>(scene.instances.size());
  gt.amodal.assign(n, AmodalMask{});
  if (!options.amodal) return;
  tbb::parallel_for(0, n, [&](int i) {
    if (!scene.instances[i].annotated) return;
    setTracingFloatMode();
    traceInstanceAmodal(es, i, gt, options, gt.amodal[i]);
  });
  int64_t rays = 0;
  for (AmodalMask& m : gt.amodal) {
    rays += m.raysTraced;
    m.pxCountAll = m.pxCountInImage = 0;
    for (int ly = 0; ly < m.h; ++ly)
      for (int lx = 0; lx < m.w; ++lx) {
        if (!m.covered[static_cast<size_t>(ly) * m.w + lx]) continue;
        ++m.pxCountAll;
        const int x = m.x0 + lx, y = m.y0 + ly;
        if (x >= 0 && y >= 0 && x < gt.width && y < gt.height) ++m.pxCountInImage;
      }
  }
  gt.amodalRays = rays;
}

GroundTruth renderGroundTruth(const EmbreeScene& es, const GroundTruthOptions& options) {
  GroundTruth gt;
  tracePrimary(es, gt);
  traceAmodal(es, options, gt);
  return gt;
}

}  // namespace binsynth
