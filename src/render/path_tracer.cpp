#include "render/path_tracer.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include "render/bsdf.h"
#include "render/sampler.h"
#include "render/sampling.h"

namespace binsynth {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct SurfaceHit {
  Vec3d p, ng, ns;  // world position, geometric and shading normals (unit, ns on the side of wo)
  Vec2d uv{0, 0};
  int material = 0;
};

// Origin offset off a surface along its geometric normal, scaled with the coordinates' size:
// Embree has no self-intersection avoidance of its own.
Vec3d offsetOrigin(const Vec3d& p, const Vec3d& ng, const Vec3d& dir) {
  const double eps = 2e-5 * (1.0 + p.cwiseAbs().maxCoeff());
  return p + (ng.dot(dir) > 0 ? eps : -eps) * ng;
}

bool intersect(const EmbreeScene& es, const Vec3d& o, const Vec3d& d, RTCRayHit& rh) {
  const float org[3] = {float(o.x()), float(o.y()), float(o.z())}, dir[3] = {float(d.x()), float(d.y()), float(d.z())};
  initRayHit(rh, org, dir, 0.0f, std::numeric_limits<float>::infinity());
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcIntersect1(es.top(), &ctx, &rh);
  return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
}

bool occluded(const EmbreeScene& es, const Vec3d& o, const Vec3d& d, double tmax) {
  RTCRay ray;
  ray.org_x = float(o.x()), ray.org_y = float(o.y()), ray.org_z = float(o.z());
  ray.dir_x = float(d.x()), ray.dir_y = float(d.y()), ray.dir_z = float(d.z());
  ray.tnear = 0.0f;
  ray.tfar = std::isfinite(tmax) ? float(tmax * (1 - 1e-4)) : std::numeric_limits<float>::infinity();  // stop short of the light
  ray.time = 0, ray.mask = 0xFFFFFFFFu, ray.id = 0, ray.flags = 0;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcOccluded1(es.top(), &ctx, &ray);
  return ray.tfar == -std::numeric_limits<float>::infinity();
}

SurfaceHit surfaceOf(const EmbreeScene& es, const Vec3d& o, const Vec3d& d, const RTCRayHit& rh, const TextureCache& tex) {
  const Scene& scene = es.scene();
  const Instance& inst = scene.instances[rh.hit.instID[0]];
  const TriangleMesh& mesh = scene.models[inst.modelIndex]->parts[rh.hit.geomID].mesh;
  const auto& tri = mesh.triangles[rh.hit.primID];
  const double u = rh.hit.u, v = rh.hit.v, w = 1 - u - v;
  const Mat3d& rot = inst.worldFromModel.linear();
  SurfaceHit s;
  s.p = o + double(rh.ray.tfar) * d;
  s.ng = (rot * Vec3d(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z)).normalized();
  const Vec3d nInterp = w * mesh.normals[tri[0]].cast<double>() + u * mesh.normals[tri[1]].cast<double>() + v * mesh.normals[tri[2]].cast<double>();
  s.ns = nInterp.squaredNorm() > 1e-20 ? (rot * nInterp).normalized() : s.ng;
  s.material = inst.partMaterials[rh.hit.geomID];
  if (!mesh.uvs.empty()) s.uv = w * mesh.uvs[tri[0]].cast<double>() + u * mesh.uvs[tri[1]].cast<double>() + v * mesh.uvs[tri[2]].cast<double>();
  if (const Texture* nm = tex.normalMap(s.material); nm && !mesh.uvs.empty()) {
    // Tangent frame from the triangle's UV parameterisation.
    const Vec3d p0 = mesh.positions[tri[0]].cast<double>(), p1 = mesh.positions[tri[1]].cast<double>(), p2 = mesh.positions[tri[2]].cast<double>();
    const Vec2d t0 = mesh.uvs[tri[0]].cast<double>(), t1 = mesh.uvs[tri[1]].cast<double>(), t2 = mesh.uvs[tri[2]].cast<double>();
    const Vec3d e1 = p1 - p0, e2 = p2 - p0;
    const Vec2d d1 = t1 - t0, d2 = t2 - t0;
    const double det = d1.x() * d2.y() - d1.y() * d2.x();
    if (std::abs(det) > 1e-20) {
      Vec3d tangent = rot * ((e1 * d2.y() - e2 * d1.y()) / det);
      tangent = (tangent - s.ns * s.ns.dot(tangent)).normalized();
      const Vec3d bitangent = s.ns.cross(tangent);
      const Vec3d m = 2 * nm->lookup(s.uv) - Vec3d::Ones();
      const double scale = scene.materials[s.material].normalScale;
      const Vec3d n = (scale * m.x() * tangent + scale * m.y() * bitangent + m.z() * s.ns).normalized();
      if (n.allFinite()) s.ns = n;
    }
  }
  // Both normals on the side the ray came from.
  if (s.ng.dot(d) > 0) s.ng = -s.ng;
  if (s.ns.dot(s.ng) < 0) s.ns = -s.ns;
  return s;
}

PrincipledBsdf bsdfAt(const Scene& scene, const TextureCache& tex, const SurfaceHit& s) {
  const Material& m = scene.materials[s.material];
  Vec3d base = m.baseColor.cast<double>();
  if (const Texture* t = tex.baseColor(s.material)) base = base.cwiseProduct(t->lookup(s.uv));
  return PrincipledBsdf(base, m.roughness, m.metallic, m.ior, m.specular);
}

// Filter importance sampling: a pixel offset drawn from the filter, weight 1.
struct FilterSampler {
  PixelFilter filter;
  double width;
  std::array<double, 257> cdf{};  // Blackman-Harris, tabulated over [-width/2, width/2]
  FilterSampler(PixelFilter f, double w) : filter(f), width(w) {
    if (f != PixelFilter::BlackmanHarris) return;
    cdf[0] = 0;
    for (int i = 0; i < 256; ++i) {
      const double x = (i + 0.5) / 256.0;  // [0, 1] across the window
      const double bh = 0.35875 - 0.48829 * std::cos(2 * kPi * x) + 0.14128 * std::cos(4 * kPi * x) - 0.01168 * std::cos(6 * kPi * x);
      cdf[i + 1] = cdf[i] + bh;
    }
    for (double& c : cdf) c /= cdf[256];
  }
  double warp1(double u) const {
    switch (filter) {
      case PixelFilter::Box: return (u - 0.5) * width;
      case PixelFilter::Gaussian: {
        // Inverse of a Gaussian with sigma = width / 6, truncated at +-width/2 (Acklam-free:
        // bisection on the erf CDF is plenty for a pixel offset).
        const double sigma = width / 6, lo0 = std::erf(-0.5 * width / (sigma * std::sqrt(2.0)));
        const double target = lo0 + u * (-2 * lo0);
        double lo = -0.5 * width, hi = 0.5 * width;
        for (int k = 0; k < 40; ++k) {
          const double mid = 0.5 * (lo + hi);
          (std::erf(mid / (sigma * std::sqrt(2.0))) < target ? lo : hi) = mid;
        }
        return 0.5 * (lo + hi);
      }
      case PixelFilter::BlackmanHarris: {
        const auto it = std::upper_bound(cdf.begin(), cdf.end(), u);
        const int i = std::clamp(static_cast<int>(it - cdf.begin()) - 1, 0, 255);
        const double t = (u - cdf[i]) / std::max(1e-12, cdf[i + 1] - cdf[i]);
        return ((i + t) / 256.0 - 0.5) * width;
      }
    }
    return 0;
  }
};

}  // namespace

const char* pixelFilterName(PixelFilter f) {
  switch (f) {
    case PixelFilter::Box: return "box";
    case PixelFilter::Gaussian: return "gaussian";
    case PixelFilter::BlackmanHarris: return "blackman_harris";
  }
  return "?";
}

Vec3d tracePath(const EmbreeScene& es, const LightSet& lights, const TextureCache& tex, const PathTracerSettings& st, const Vec3d& org,
                const Vec3d& dir0, PixelSampler& sampler, int64_t& rays) {
  const Scene& scene = es.scene();
  Vec3d L = Vec3d::Zero(), beta = Vec3d::Ones();
  Vec3d o = org, d = dir0.normalized();
  bool specularChain = true;  // camera ray or a path that can only be continued by BSDF sampling
  double prevPdf = 0;         // BSDF pdf of the direction that led here
  Vec3d prevP = org;
  int diffuseBounces = 0, glossyBounces = 0;
  for (int depth = 0;; ++depth) {
    RTCRayHit rh;
    ++rays;
    const bool hitSurface = intersect(es, o, d, rh);
    const double tSurf = hitSurface ? double(rh.ray.tfar) : kInf;
    LightHit lh;
    if (lights.intersect(o, d, tSurf, lh)) {
      const double w = specularChain ? 1.0 : powerHeuristic(prevPdf, lights.pdf(lh.light, prevP, d, lh.t));
      L += beta.cwiseProduct(lh.Le) * w;
      break;
    }
    if (!hitSurface) {
      if (lights.hasEnvironment()) {
        const double w = specularChain ? 1.0 : powerHeuristic(prevPdf, lights.environmentPdf(d));
        L += beta.cwiseProduct(lights.environment(d)) * w;
      }
      break;
    }
    const SurfaceHit s = surfaceOf(es, o, d, rh, tex);
    const PrincipledBsdf bsdf = bsdfAt(scene, tex, s);
    const Frame frame(s.ns);
    const Vec3d wo = frame.toLocal(-d);
    if (wo.z() <= 0) break;
    // Lobes the path may still continue through (total and per-lobe bounce limits, as Cycles
    // counts them). Direct light reaches the eye through every lobe; only lobes that can
    // continue compete with light sampling in MIS, the others are light-sampled alone.
    PrincipledBsdf::Lobes cont;
    cont.diffuse = depth < st.maxBounces && diffuseBounces < st.maxDiffuseBounces;
    cont.glossy = depth < st.maxBounces && glossyBounces < st.maxGlossyBounces;

    // Next-event estimation.
    const Vec2d uPick = sampler.next2D();
    const Vec2d uLight = sampler.next2D();
    if (!lights.empty()) {
      const LightSample ls = lights.sample(s.p, uPick.x(), uLight);
      if (ls.pdf > 0 && ls.Li.maxCoeff() > 0 && ls.wi.dot(s.ng) > 0) {
        const Vec3d wi = frame.toLocal(ls.wi);
        const double cosI = std::abs(wi.z());
        const Vec3d fAll = bsdf.eval(wo, wi);
        if (fAll.maxCoeff() > 0) {
          ++rays;
          const Vec3d so = offsetOrigin(s.p, s.ng, ls.wi);
          if (!occluded(es, so, ls.wi, ls.dist)) {
            Vec3d f = fAll;
            if (!ls.delta && cont.any()) {
              const bool allLobes = cont.diffuse && cont.glossy;  // the common case: no second eval
              const Vec3d fCont = allLobes ? fAll : bsdf.eval(wo, wi, cont);
              f = (fAll - fCont) + fCont * powerHeuristic(ls.pdf, bsdf.pdf(wo, wi, cont));
            }
            L += beta.cwiseProduct(f).cwiseProduct(ls.Li) * (cosI / ls.pdf);
          }
        }
      }
    }
    if (!cont.any()) break;

    // Continue by sampling the lobes that may continue.
    const Vec2d uBsdf = sampler.next2D();
    const Vec2d uDir = sampler.next2D();
    const BsdfSample bs = bsdf.sample(wo, uBsdf.x(), uDir, cont);
    if (bs.lobe == Lobe::None) break;
    if (bs.lobe == Lobe::Diffuse) ++diffuseBounces;
    if (bs.lobe == Lobe::Glossy) ++glossyBounces;
    const Vec3d wiWorld = frame.toWorld(bs.wi);
    if (wiWorld.dot(s.ng) <= 0) break;  // shading normal points below the geometry
    beta = beta.cwiseProduct(bs.f) * (std::abs(bs.wi.z()) / bs.pdf);
    if (!beta.allFinite() || beta.maxCoeff() <= 0) break;
    if (depth + 1 >= st.rouletteDepth) {
      const double q = std::max(0.05, 1 - beta.maxCoeff());
      if (uBsdf.y() < q) break;
      beta /= 1 - q;
    }
    specularChain = false;
    prevPdf = bs.pdf;
    prevP = s.p;
    o = offsetOrigin(s.p, s.ng, wiWorld);
    d = wiWorld;
  }
  return L;
}

ImageF renderPathTraced(const EmbreeScene& es, const LightSet& lights, const TextureCache& tex, const PathTracerSettings& st,
                        PathTracerStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  const Scene& scene = es.scene();
  const PinholeIntrinsics& k = scene.camera.intrinsics;
  const int W = k.width;
  const int wx0 = st.windowW > 0 ? st.windowX0 : 0, wy0 = st.windowW > 0 ? st.windowY0 : 0;
  const int ww = st.windowW > 0 ? st.windowW : k.width, wh = st.windowW > 0 ? st.windowH : k.height;
  ImageF img(ww, wh, 3, 0.0f);
  const FilterSampler filter(st.filter, st.filterWidth);
  const Mat3d rot = scene.camera.worldFromCam.linear();
  const Vec3d org = scene.camera.worldFromCam.translation();
  const double scale = std::pow(2.0, st.exposure) / std::max(1, st.spp);
  constexpr int kTile = 16;
  const int tilesX = (ww + kTile - 1) / kTile, tilesY = (wh + kTile - 1) / kTile;
  tbb::enumerable_thread_specific<int64_t> rayCount(0);
  tbb::parallel_for(tbb::blocked_range<int>(0, tilesX * tilesY), [&](const tbb::blocked_range<int>& r) {
    setTracingFloatMode();
    int64_t& rays = rayCount.local();
    for (int tile = r.begin(); tile != r.end(); ++tile) {
      const int tx0 = (tile % tilesX) * kTile, ty0 = (tile / tilesX) * kTile;
      for (int ly = ty0; ly < std::min(ty0 + kTile, wh); ++ly)
        for (int lx = tx0; lx < std::min(tx0 + kTile, ww); ++lx) {
          const int x = wx0 + lx, y = wy0 + ly;
          Vec3d sum = Vec3d::Zero();
          const uint32_t pixel = static_cast<uint32_t>(y) * static_cast<uint32_t>(W) + static_cast<uint32_t>(x);
          for (int s = st.firstSample; s < st.firstSample + st.spp; ++s) {
            PixelSampler sampler(st.seed, pixel, static_cast<uint32_t>(s));
            const Vec2d uf = sampler.next2D();
            const double px = x + filter.warp1(uf.x()), py = y + filter.warp1(uf.y());
            const Vec3d dir = rot * k.camRayThrough(px, py);
            Vec3d Lr = tracePath(es, lights, tex, st, org, dir, sampler, rays);
            if (!Lr.allFinite()) Lr = Vec3d::Zero();  // a NaN sample must not poison the pixel
            sum += Lr;
          }
          for (int c = 0; c < 3; ++c) img.at(lx, ly, c) = static_cast<float>(sum[c] * scale);
        }
    }
  });
  if (stats) {
    stats->rays = 0;
    for (int64_t r : rayCount) stats->rays += r;
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return img;
}

}  // namespace binsynth
