#include "codebook/codebook_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/light_set.h"
#include "render/screen_bounds.h"
#include "render/texture.h"

namespace binsynth {

namespace {

// Per-pixel geometry of the object in a rectangle of the full render.
struct HitBuffer {
  int x0 = 0, y0 = 0, w = 0, h = 0;
  std::vector<float> t;         // 0 = no hit; else the ray parameter (= depth z in mm)
  std::vector<Vec3f> nModel;    // interpolated model-frame normal
  bool at(int x, int y, size_t& i) const {
    const int lx = x - x0, ly = y - y0;
    if (lx < 0 || ly < 0 || lx >= w || ly >= h) return false;
    i = static_cast<size_t>(ly) * w + lx;
    return t[i] > 0;
  }
};

// Traces pixels [x0, x0+w) x [y0, y0+h) (restricted to `hull` spans if non-empty) against the
// model BVH in the model frame.
HitBuffer traceRect(const EmbreeScene& es, const Rigid3d& camFromModel, const PinholeIntrinsics& k, int x0, int y0, int w, int h,
                    const Polygon2& hull, int64_t& rays) {
  HitBuffer b;
  b.x0 = x0, b.y0 = y0, b.w = w, b.h = h;
  b.t.assign(static_cast<size_t>(w) * h, 0.0f);
  b.nModel.assign(static_cast<size_t>(w) * h, Vec3f::Zero());
  const Rigid3d modelFromCam = camFromModel.inverse(Eigen::Isometry);
  const Mat3d rot = modelFromCam.linear();
  const Vec3d o = modelFromCam.translation();
  const Model& model = *es.scene().models[0];
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 rh;
  Valid16 valid;
  for (int by = 0; by < h; by += 4) {
    int bxStart = 0, bxEnd = w;
    if (!hull.empty()) {
      double xmin, xmax;
      if (!bandSpan(hull, y0 + by - 1.0, y0 + by + 4.0, xmin, xmax)) continue;
      bxStart = std::max(0, (static_cast<int>(std::floor(xmin - 1.0)) - x0) / 4 * 4);
      bxEnd = std::min(w, static_cast<int>(std::ceil(xmax + 1.0)) - x0 + 1);
    }
    for (int bx = bxStart; bx < bxEnd; bx += 4) {
      for (int j = 0; j < 16; ++j) {
        const int lx = bx + (j & 3), ly = by + (j >> 2);
        valid.v[j] = (lx < w && ly < h) ? -1 : 0;
        rays += valid.v[j] != 0;
        const Vec3d d = rot * k.camRayThrough(x0 + lx, y0 + ly);
        rh.ray.org_x[j] = float(o.x()), rh.ray.org_y[j] = float(o.y()), rh.ray.org_z[j] = float(o.z());
        rh.ray.dir_x[j] = float(d.x()), rh.ray.dir_y[j] = float(d.y()), rh.ray.dir_z[j] = float(d.z());
        rh.ray.tnear[j] = 0.0f, rh.ray.tfar[j] = std::numeric_limits<float>::infinity();
        rh.ray.time[j] = 0, rh.ray.mask[j] = ~0u, rh.ray.id[j] = 0, rh.ray.flags[j] = 0;
        rh.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid.v, es.model(0), &ctx, &rh);
      for (int j = 0; j < 16; ++j) {
        if (!valid.v[j] || rh.hit.geomID[j] == RTC_INVALID_GEOMETRY_ID) continue;
        const size_t i = static_cast<size_t>(by + (j >> 2)) * w + bx + (j & 3);
        const TriangleMesh& mesh = model.parts[rh.hit.geomID[j]].mesh;
        const auto& tri = mesh.triangles[rh.hit.primID[j]];
        const float u = rh.hit.u[j], v = rh.hit.v[j];
        b.t[i] = rh.ray.tfar[j];
        b.nModel[i] = (1 - u - v) * mesh.normals[tri[0]] + u * mesh.normals[tri[1]] + v * mesh.normals[tri[2]];
      }
    }
  }
  return b;
}

// AAE calc_2d_bbox of the mask, then extract_square_patch with black padding.
CodebookEntry cropFrom(const HitBuffer& hb, const Mat3d& camFromModelRot, const CodebookRenderSettings& s, const EmbreeScene* es,
                       const Rigid3d& camFromModel) {
  CodebookEntry e;
  const PinholeIntrinsics& k = s.k;
  int xmin = std::numeric_limits<int>::max(), ymin = xmin, xmax = -1, ymax = -1;
  for (int ly = 0; ly < hb.h; ++ly)
    for (int lx = 0; lx < hb.w; ++lx)
      if (hb.t[static_cast<size_t>(ly) * hb.w + lx] > 0) {
        xmin = std::min(xmin, hb.x0 + lx), xmax = std::max(xmax, hb.x0 + lx);
        ymin = std::min(ymin, hb.y0 + ly), ymax = std::max(ymax, hb.y0 + ly);
      }
  const int S = s.cropSize;
  e.bgr.assign(static_cast<size_t>(S) * S * 3, 0);
  if (s.depth) e.depth.assign(static_cast<size_t>(S) * S, 0.0f);
  if (xmax < 0) return e;
  e.empty = false;
  const int bx0 = std::max(xmin - 1, 0), by0 = std::max(ymin - 1, 0);
  const int bx1 = std::min(xmax + 1, k.width - 1), by1 = std::min(ymax + 1, k.height - 1);
  const int w = bx1 - bx0, h = by1 - by0;
  e.box = {bx0, by0, w, h};
  const int side = static_cast<int>(std::max(w, h) * s.padFactor);
  const int left = static_cast<int>(bx0 + w / 2.0 - side / 2.0), top = static_cast<int>(by0 + h / 2.0 - side / 2.0);
  // Source pixel of each crop pixel (OpenCV INTER_NEAREST: floor(dst * src / dst_size)).
  std::vector<int> srcX(S), srcY(S);
  for (int i = 0; i < S; ++i) {
    srcX[i] = left + static_cast<int>(std::floor(i * double(side) / S));
    srcY[i] = top + static_cast<int>(std::floor(i * double(side) / S));
  }
  std::vector<Vec3d> pathColours;
  if (s.pathTraced) {
    // Path-trace the crop's source window (only where the object is; the rest stays black).
    Scene scene;
    scene.camera.intrinsics = k;
    scene.camera.worldFromCam = Rigid3d::Identity();
    scene.models = {es->scene().models[0]};
    const int mat = scene.addMaterial(s.material);
    scene.addInstance("object", 0, camFromModel, mat);
    Light l;
    l.type = LightType::Point;
    l.position = s.lightCam;
    l.intensity = 1.0;
    scene.lights = {l};
    EmbreeDevice device;
    EmbreeScene pes(device, scene);
    const LightSet lights(scene.lights);
    const TextureCache tex(scene);
    PathTracerSettings st = s.pathTracer;
    st.windowX0 = std::max(0, left);
    st.windowY0 = std::max(0, top);
    st.windowW = std::min(k.width, left + side) - st.windowX0;
    st.windowH = std::min(k.height, top + side) - st.windowY0;
    if (st.windowW > 0 && st.windowH > 0) {
      const ImageF img = renderPathTraced(pes, lights, tex, st);
      pathColours.resize(static_cast<size_t>(side) * side, Vec3d::Zero());
      for (int y = 0; y < st.windowH; ++y)
        for (int x = 0; x < st.windowW; ++x) {
          const int cx = st.windowX0 + x - left, cy = st.windowY0 + y - top;
          pathColours[static_cast<size_t>(cy) * side + cx] = Vec3d(img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2));
        }
    }
  }
  // Shade each covered source pixel once (the resize repeats most of them), as BGR bytes.
  std::vector<std::array<uint8_t, 3>> shaded(hb.t.size());
  for (int ly = 0; ly < hb.h; ++ly)
    for (int lx = 0; lx < hb.w; ++lx) {
      const size_t i = static_cast<size_t>(ly) * hb.w + lx;
      if (!(hb.t[i] > 0)) continue;
      const int x = hb.x0 + lx, y = hb.y0 + ly;
      Vec3d c;
      if (s.pathTraced) {
        const int cx = x - left, cy = y - top;
        c = (pathColours.empty() || cx < 0 || cy < 0 || cx >= side || cy >= side) ? Vec3d::Zero()
                                                                                 : pathColours[static_cast<size_t>(cy) * side + cx];
      } else {
        const Vec3d p = k.camRayThrough(x, y) * double(hb.t[i]);
        Vec3d n = (camFromModelRot * hb.nModel[i].cast<double>()).normalized();
        if (n.dot(p) > 0) n = -n;
        const Vec3d l = (s.lightCam - p).normalized(), view = (-p).normalized();
        const double ndl = std::max(0.0, n.dot(l));
        const Vec3d r = 2 * n.dot(l) * n - l;
        c = s.ambient * s.color + s.diffuse * ndl * s.color + Vec3d::Constant(s.specular * std::max(0.0, r.dot(view)));
      }
      for (int ch = 0; ch < 3; ++ch) shaded[i][ch] = static_cast<uint8_t>(std::lround(255.0 * std::clamp(c[2 - ch], 0.0, 1.0)));  // BGR
    }
  for (int v = 0; v < S; ++v)
    for (int u = 0; u < S; ++u) {
      size_t i;
      const int x = srcX[u], y = srcY[v];
      if (x < 0 || y < 0 || x >= k.width || y >= k.height || !hb.at(x, y, i)) continue;
      const size_t o = (static_cast<size_t>(v) * S + u) * 3;
      e.bgr[o] = shaded[i][0];
      e.bgr[o + 1] = shaded[i][1];
      e.bgr[o + 2] = shaded[i][2];
      if (s.depth) e.depth[static_cast<size_t>(v) * S + u] = hb.t[i];
    }
  return e;
}

Rigid3d poseOf(const Mat3d& r, double distance) {
  Rigid3d x = Rigid3d::Identity();
  x.linear() = r;
  x.translation() = Vec3d(0, 0, distance);
  return x;
}

}  // namespace

CodebookEntry renderCodebookEntry(const EmbreeScene& es, const Mat3d& camFromModelRot, const CodebookRenderSettings& s, int64_t* rays) {
  const Rigid3d camFromModel = poseOf(camFromModelRot, s.distance);
  const Aabb3d& box = es.modelBounds(0);
  int x0, y0, x1, y1;
  int64_t n = 0;
  HitBuffer hb;
  if (projectedRect(box, camFromModel, s.k, 0, 0, s.k.width - 1, s.k.height - 1, x0, y0, x1, y1))
    hb = traceRect(es, camFromModel, s.k, x0, y0, x1 - x0 + 1, y1 - y0 + 1, projectedHull(box, camFromModel, s.k), n);
  if (rays) *rays += n;
  return cropFrom(hb, camFromModelRot, s, &es, camFromModel);
}

CodebookEntry renderCodebookEntryNaive(const EmbreeScene& es, const Mat3d& camFromModelRot, const CodebookRenderSettings& s) {
  const Rigid3d camFromModel = poseOf(camFromModelRot, s.distance);
  int64_t n = 0;
  const HitBuffer hb = traceRect(es, camFromModel, s.k, 0, 0, s.k.width, s.k.height, {}, n);
  return cropFrom(hb, camFromModelRot, s, &es, camFromModel);
}

}  // namespace binsynth
