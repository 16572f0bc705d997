#include "render/object_trace.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/screen_bounds.h"

namespace binsynth {

namespace {

struct Rect {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // inclusive
  bool empty() const { return x1 < x0 || y1 < y0; }
};

// Traces object `index` over `r` (restricted to `hull` spans if non-empty) into `b`, keeping the
// nearest hit of every pixel.
void traceInto(PixelHits& b, const EmbreeScene& es, const PlacedObject& obj, uint8_t index, const PinholeIntrinsics& k, const Rect& r,
               const Polygon2& hull, int64_t& rays) {
  const Rigid3d modelFromCam = obj.camFromModel.inverse(Eigen::Isometry);
  const Mat3d rot = modelFromCam.linear();
  const Vec3d o = modelFromCam.translation();
  const RTCScene bvh = es.model(obj.model);
  const int w = r.x1 - r.x0 + 1, h = r.y1 - r.y0 + 1;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 rh;
  Valid16 valid;
  for (int by = 0; by < h; by += 4) {
    int bxStart = 0, bxEnd = w;
    if (!hull.empty()) {
      double xmin, xmax;
      if (!bandSpan(hull, r.y0 + by - 1.0, r.y0 + by + 4.0, xmin, xmax)) continue;
      bxStart = std::max(0, (static_cast<int>(std::floor(xmin - 1.0)) - r.x0) / 4 * 4);
      bxEnd = std::min(w, static_cast<int>(std::ceil(xmax + 1.0)) - r.x0 + 1);
    }
    for (int bx = bxStart; bx < bxEnd; bx += 4) {
      for (int j = 0; j < 16; ++j) {
        const int lx = bx + (j & 3), ly = by + (j >> 2);
        valid.v[j] = (lx < w && ly < h) ? -1 : 0;
        rays += valid.v[j] != 0;
        const Vec3d d = rot * k.camRayThrough(r.x0 + lx, r.y0 + ly);
        rh.ray.org_x[j] = float(o.x()), rh.ray.org_y[j] = float(o.y()), rh.ray.org_z[j] = float(o.z());
        rh.ray.dir_x[j] = float(d.x()), rh.ray.dir_y[j] = float(d.y()), rh.ray.dir_z[j] = float(d.z());
        rh.ray.tnear[j] = 0.0f, rh.ray.tfar[j] = std::numeric_limits<float>::infinity();
        rh.ray.time[j] = 0, rh.ray.mask[j] = ~0u, rh.ray.id[j] = 0, rh.ray.flags[j] = 0;
        rh.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid.v, bvh, &ctx, &rh);
      for (int j = 0; j < 16; ++j) {
        if (!valid.v[j] || rh.hit.geomID[j] == RTC_INVALID_GEOMETRY_ID) continue;
        const size_t i = static_cast<size_t>(r.y0 + by + (j >> 2) - b.y0) * b.w + (r.x0 + bx + (j & 3) - b.x0);
        if (b.t[i] > 0 && !(rh.ray.tfar[j] < b.t[i])) continue;
        b.t[i] = rh.ray.tfar[j];
        b.part[i] = rh.hit.geomID[j];
        b.prim[i] = rh.hit.primID[j];
        b.bary[i] = Vec2f(rh.hit.u[j], rh.hit.v[j]);
        b.object[i] = index;
      }
    }
  }
}

}  // namespace

PixelHits traceObjects(const EmbreeScene& es, const std::vector<PlacedObject>& objects, const PinholeIntrinsics& k, int64_t* rays,
                       bool wholeCanvas) {
  std::vector<Rect> rects(objects.size());
  Rect all{0, 0, k.width - 1, k.height - 1}, u;
  for (size_t n = 0; n < objects.size(); ++n) {
    Rect& r = rects[n];
    if (wholeCanvas) r = all;
    else if (!projectedRect(es.modelBounds(objects[n].model), objects[n].camFromModel, k, 0, 0, k.width - 1, k.height - 1, r.x0, r.y0, r.x1, r.y1))
      r = Rect{};
    if (r.empty()) continue;
    if (u.empty()) u = r;
    u = Rect{std::min(u.x0, r.x0), std::min(u.y0, r.y0), std::max(u.x1, r.x1), std::max(u.y1, r.y1)};
  }
  PixelHits b;
  if (u.empty()) return b;
  b.x0 = u.x0, b.y0 = u.y0, b.w = u.x1 - u.x0 + 1, b.h = u.y1 - u.y0 + 1;
  const size_t n = static_cast<size_t>(b.w) * b.h;
  b.t.assign(n, 0.0f);
  b.part.assign(n, 0);
  b.prim.assign(n, 0);
  b.bary.assign(n, Vec2f::Zero());
  b.object.assign(n, 0);
  int64_t count = 0;
  for (size_t o = 0; o < objects.size(); ++o)
    if (!rects[o].empty())
      traceInto(b, es, objects[o], static_cast<uint8_t>(o), k, rects[o],
                wholeCanvas ? Polygon2{} : projectedHull(es.modelBounds(objects[o].model), objects[o].camFromModel, k), count);
  if (rays) *rays += count;
  return b;
}

}  // namespace binsynth
