#include "render/path_tracer.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <vector>

#include "render/adaptive_sampling.h"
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
  Vec3d vertexColor{1, 1, 1};  // the mesh's interpolated linear vertex colour, where its material uses them
  MapValues maps;              // the material's textures at uv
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

// Rays towards a light sample at distance `dist` (shadow rays, the emitter blocking test) stop
// just short of it.
double shortOfLight(double dist) { return std::isfinite(dist) ? dist * (1 - 1e-4) : kInf; }

void setPacketLane(RTCRayHit16& p, int j, const Vec3d& o, const Vec3d& d) {
  const float org[3] = {float(o.x()), float(o.y()), float(o.z())}, dir[3] = {float(d.x()), float(d.y()), float(d.z())};
  initRayHitLane(p, j, org, dir);
}

// Lane j of a packet as a single-ray hit.
RTCRayHit packetLane(const RTCRayHit16& p, int j) {
  RTCRayHit r;
  r.ray.org_x = p.ray.org_x[j], r.ray.org_y = p.ray.org_y[j], r.ray.org_z = p.ray.org_z[j];
  r.ray.dir_x = p.ray.dir_x[j], r.ray.dir_y = p.ray.dir_y[j], r.ray.dir_z = p.ray.dir_z[j];
  r.ray.tnear = p.ray.tnear[j], r.ray.tfar = p.ray.tfar[j], r.ray.time = 0, r.ray.mask = p.ray.mask[j], r.ray.id = 0, r.ray.flags = 0;
  r.hit.Ng_x = p.hit.Ng_x[j], r.hit.Ng_y = p.hit.Ng_y[j], r.hit.Ng_z = p.hit.Ng_z[j];
  r.hit.u = p.hit.u[j], r.hit.v = p.hit.v[j];
  r.hit.primID = p.hit.primID[j], r.hit.geomID = p.hit.geomID[j], r.hit.instID[0] = p.hit.instID[0][j];
  return r;
}

// `coneWidth`: the width of the ray's footprint at the hit (world units), for the textures' level.
SurfaceHit surfaceOf(const EmbreeScene& es, const Vec3d& o, const Vec3d& d, const RTCRayHit& rh, const TextureCache& tex, double coneWidth) {
  const Scene& scene = es.scene();
  const Instance& inst = scene.instances[rh.hit.instID[0]];
  const TriangleMesh& mesh = scene.models[inst.modelIndex]->parts[rh.hit.geomID].mesh;
  const auto& tri = mesh.triangles[rh.hit.primID];
  const double u = rh.hit.u, v = rh.hit.v, w = 1 - u - v;
  const Mat3d& rot = inst.worldFromModel.linear();
  SurfaceHit s;
  s.p = o + double(rh.ray.tfar) * d;
  s.ng = unit(rot * Vec3d(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
  const Vec3d nInterp = w * mesh.normals[tri[0]].cast<double>() + u * mesh.normals[tri[1]].cast<double>() + v * mesh.normals[tri[2]].cast<double>();
  s.ns = nInterp.squaredNorm() > 1e-20 ? unit(rot * nInterp) : s.ng;
  s.material = inst.partMaterials[rh.hit.geomID];
  if (!mesh.linearColors.empty() && scene.materials[s.material].vertexColors)
    s.vertexColor = w * mesh.linearColors[tri[0]].cast<double>() + u * mesh.linearColors[tri[1]].cast<double>() + v * mesh.linearColors[tri[2]].cast<double>();
  // Texture coordinates and the direction of increasing u (model frame), for normal maps.
  const Material& mat = scene.materials[s.material];
  Vec3d tangentModel = Vec3d::Zero();
  const MaterialMaps& maps = tex.maps(s.material);
  double uvPerWorldSq = 0;  // (uv units per world unit along the surface)^2
  if (mat.projectionTileMm > 0) {
    const Vec3d pm = rot.transpose() * (s.p - inst.worldFromModel.translation());  // model frame
    s.uv = boxProjection(mat, pm, Vec3d(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z), tangentModel);
    const double perTile = 1.0 / mat.projectionTileMm;
    uvPerWorldSq = perTile * perTile;
  } else if (!mesh.uvs.empty()) {
    s.uv = (w * mesh.uvs[tri[0]].cast<double>() + u * mesh.uvs[tri[1]].cast<double>() + v * mesh.uvs[tri[2]].cast<double>())
               .cwiseProduct(mat.uvScale.cast<double>());
    // Tangent from the triangle's UV parameterisation.
    const Vec3d p0 = mesh.positions[tri[0]].cast<double>(), p1 = mesh.positions[tri[1]].cast<double>(), p2 = mesh.positions[tri[2]].cast<double>();
    const Vec2d t0 = mesh.uvs[tri[0]].cast<double>(), t1 = mesh.uvs[tri[1]].cast<double>(), t2 = mesh.uvs[tri[2]].cast<double>();
    const Vec3d e1 = p1 - p0, e2 = p2 - p0;
    const Vec2d d1 = t1 - t0, d2 = t2 - t0;
    const double det = d1.x() * d2.y() - d1.y() * d2.x();
    if (maps.hasNormal && std::abs(det) > 1e-20) tangentModel = (e1 * d2.y() - e2 * d1.y()) / det;
    if (maps.any()) uvPerWorldSq = std::abs(det * mat.uvScale.x() * mat.uvScale.y()) / std::max(e1.cross(e2).norm(), 1e-30);  // uv area / area
  }
  if (maps.any()) {
    // The footprint across the surface: the cone's width stretched by the incidence (the
    // geometric mean of the ellipse's axes, width and width / cos).
    const double cosIn = std::max(std::abs(d.dot(s.ng)), 1.0 / 64);
    s.maps = maps.sample(s.uv, coneWidth * coneWidth * uvPerWorldSq / cosIn);
  }
  if (maps.hasNormal && tangentModel.squaredNorm() > 0) {
    Vec3d tangent = rot * tangentModel;
    tangent = unit(tangent - s.ns * s.ns.dot(tangent));
    const Vec3d bitangent = s.ns.cross(tangent);
    const Vec3d m = 2 * s.maps.normal - Vec3d::Ones();  // green = +v (a DirectX map's flipped by the lookup)
    const double scale = mat.normalScale;
    const Vec3d n = unit(scale * m.x() * tangent + scale * m.y() * bitangent + m.z() * s.ns);
    if (n.allFinite()) s.ns = n;
  }
  // Both normals on the side the ray came from.
  if (s.ng.dot(d) > 0) s.ng = -s.ng;
  if (s.ns.dot(s.ng) < 0) s.ns = -s.ns;
  return s;
}

PrincipledBsdf bsdfAt(const Scene& scene, const TextureCache& tex, const SurfaceHit& s) {
  const Material& m = scene.materials[s.material];
  const MaterialMaps& maps = tex.maps(s.material);
  Vec3d base = m.baseColor.cast<double>().cwiseProduct(s.vertexColor);
  if (maps.hasColor) base = base.cwiseProduct(s.maps.color);
  if (m.vertexColors) base = base.cwiseMin(1.0);  // a jittered factor over vertex colours may pass 1
  double roughness = m.roughness, metallic = m.metallic;
  if (maps.hasRoughness) roughness = std::clamp(roughness * s.maps.roughness, 0.0, 1.0);
  if (maps.hasMetallic) metallic = std::clamp(metallic * s.maps.metallic, 0.0, 1.0);
  return PrincipledBsdf(base, roughness, metallic, m.ior, m.specular);
}

// Filter importance sampling: a pixel offset drawn from the filter, weight 1. The filter's
// inverse CDF is tabulated once (the warp runs twice per camera ray).
class FilterSampler {
 public:
  FilterSampler(PixelFilter f, double width) {
    constexpr int kFine = 4096;
    std::vector<double> cdf(kFine + 1, 0.0);
    for (int i = 0; i < kFine; ++i) cdf[i + 1] = cdf[i] + weight(f, (i + 0.5) / kFine);
    for (double& c : cdf) c /= cdf[kFine];
    int i = 0;
    for (int k = 0; k <= kInv; ++k) {
      const double u = double(k) / kInv;
      while (i < kFine - 1 && cdf[i + 1] < u) ++i;
      const double t = std::clamp((u - cdf[i]) / std::max(1e-15, cdf[i + 1] - cdf[i]), 0.0, 1.0);
      inv_[k] = ((i + t) / kFine - 0.5) * width;
    }
  }
  double warp1(double u) const {
    const double x = u * kInv;
    const int k = std::min(kInv - 1, static_cast<int>(x));
    return inv_[k] + (x - k) * (inv_[k + 1] - inv_[k]);
  }

 private:
  static constexpr int kInv = 1024;
  // Filter weight at x in [0, 1] across its window.
  static double weight(PixelFilter f, double x) {
    switch (f) {
      case PixelFilter::Box: return 1.0;
      case PixelFilter::Gaussian: {
        const double z = (x - 0.5) * 6;  // sigma = width / 6, truncated at +-3 sigma
        return std::exp(-0.5 * z * z);
      }
      case PixelFilter::BlackmanHarris:
        return 0.35875 - 0.48829 * std::cos(2 * kPi * x) + 0.14128 * std::cos(4 * kPi * x) - 0.01168 * std::cos(6 * kPi * x);
    }
    return 1.0;
  }
  std::array<double, kInv + 1> inv_{};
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

namespace {

// What stays the same along all paths of an image.
struct TraceContext {
  const EmbreeScene& es;
  const LightSet& lights;
  const TextureCache& tex;
  const PathTracerSettings& st;
};

// A path between two vertices: where its next ray goes and what it carries.
struct PathState {
  Vec3d L = Vec3d::Zero(), beta = Vec3d::Ones();
  // Throughput of the lobes that could not continue at the last vertex, for the direction the
  // continuation took: they see a constant sky through that ray (the sky is not light-sampled
  // where paths continue, so this is their only estimate of it).
  Vec3d betaSky = Vec3d::Zero();
  bool skyOnly = false;  // the ray is a last vertex's look for a constant sky, nothing else
  Vec3d o = Vec3d::Zero(), d = Vec3d::UnitZ();  // the ray to trace next (d unit length)
  bool specularChain = true;  // camera ray or a path that can only be continued by BSDF sampling
  double prevPdf = 0;         // BSDF pdf of the direction that led here
  Vec3d prevP = Vec3d::Zero();
  int depth = 0, diffuseBounces = 0, glossyBounces = 0;
  bool done = false;
  // The first hit's features (for the denoiser).
  Vec3d albedo = Vec3d::Ones(), normal = Vec3d::Zero();
  double hitDistance = 0;
  int firstInstance = -1;  // instance of the first hit, -1 = none
  // The ray's cone (Akenine-Moller et al. 2019, "Texture level of detail strategies for real-time
  // ray tracing"): its width at the origin and its spread angle (radians), for texture levels.
  double coneWidth = 0, coneSpread = 0;
  PathState() = default;
  PathState(const Vec3d& org, const Vec3d& dir) : o(org), d(dir), prevP(org) {}
};

// A light sample's shadow ray and what it adds to L when unoccluded.
struct ShadowRay {
  bool cast = false;
  Vec3d o = Vec3d::Zero(), d = Vec3d::Zero();
  double tmax = kInf;  // distance to the light sample (the ray stops just short of it)
  Vec3d contribution = Vec3d::Zero();
};

// Which lobes a path vertex continues through, and which lobes its continuation ray is drawn from.
struct LobePlan {
  // Lobes that reflect anything (a metal has no diffuse lobe); of those, the lobes the path may
  // still continue through (total and per-lobe bounce limits, as Cycles counts them) and the
  // stuck ones. Direct light reaches the eye through every lobe; only the lobes that continue
  // compete with light sampling in MIS, the stuck ones are light-sampled alone.
  PrincipledBsdf::Lobes present, cont, stuck;
  // No lobe continues: a last vertex, whose ray only looks for a constant sky.
  bool skyOnly = false;
  // Under a constant sky the stuck lobes see the sky through the continuation ray. From
  // kMixtureSpp samples per pixel on, that ray is drawn from all present lobes (as Cycles picks
  // among all closures) and each lobe's value is weighed by the mixture's density; below, it is
  // drawn from the continuing lobes alone, and a glossy lobe's sky comes through diffuse
  // directions. Only the continuing lobes' share goes on past the next surface.
  bool skyForStuck = false;
  bool mixture = false;
  PrincipledBsdf::Lobes drawn;  // the lobes the continuation ray is drawn from
  // In the mixture the stuck lobes are picked with kStuckShare of their albedo weight: they
  // bring only the sky, the continuing lobes also everything beyond the next surface.
  LobeChoice choice;
};

// Measured on const_env (16 and 32 spp, raw): a stuck weight of 1 gave 37.96 / 41.83 dB, 0.5
// 38.29 / 42.10, 0.25 to 0.12 38.5 / 42.2 (the 10 % floor of the lobe choice then holds); the
// continuing lobes alone, 37.96 / 41.49.
constexpr double kStuckShare = 0.25;
// Below this, a pixel's few samples pick a stuck lobe (a tenth of the rays) once or not at all,
// and that one pick, weighed 10x, is salt noise the denoiser keeps. On const_env the continuing
// lobes alone did better up to 8-12 spp raw (8 spp: 34.67 dB against 34.57) and up to 12 spp
// denoised (3 spp: 43.68 against 43.32; 12 spp: 49.35 against 49.06).
constexpr int kMixtureSpp = 16;

// A diffuse bounce's cone spread (radians): its hit integrates the texture over a wide area, so
// it reads a coarse level (the level's mean is the area's mean).
constexpr double kDiffuseSpread = 0.5;

LobePlan planLobes(const PrincipledBsdf& bsdf, const PathState& path, const PathTracerSettings& st, bool constantSky) {
  LobePlan p;
  p.present = bsdf.nonZeroLobes();
  p.cont.diffuse = p.present.diffuse && path.depth < st.maxBounces && path.diffuseBounces < st.maxDiffuseBounces;
  p.cont.glossy = p.present.glossy && path.depth < st.maxBounces && path.glossyBounces < st.maxGlossyBounces;
  p.stuck = {p.present.diffuse && !p.cont.diffuse, p.present.glossy && !p.cont.glossy};
  p.skyOnly = !p.cont.any();
  p.skyForStuck = !p.skyOnly && constantSky && p.stuck.any();
  p.mixture = p.skyForStuck && st.spp >= kMixtureSpp;
  p.drawn = p.skyOnly || p.mixture ? p.present : p.cont;
  if (p.mixture) p.choice = LobeChoice{p.stuck.diffuse ? kStuckShare : 1.0, p.stuck.glossy ? kStuckShare : 1.0};
  return p;
}

// One path vertex: given the hit `rh` of the path's ray (geomID invalid for a miss), adds what
// that ray sees of the emitters, shades the surface and returns its next-event shadow ray, and
// moves the path on to its continuation ray (or marks it done). The caller traces both rays,
// one at a time or a packet of paths at once: the result does not depend on which. Not for a
// path whose ray only looks for the sky (lookForSky).
ShadowRay shadeVertex(const TraceContext& c, PathState& path, const RTCRayHit& rh, PixelSampler& sampler) {
  const PathTracerSettings& st = c.st;
  const LightSet& lights = c.lights;
  ShadowRay shadow;
  path.done = true;
  const bool hitSurface = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  const double tSurf = hitSurface ? double(rh.ray.tfar) : kInf;
  LightHit lh;
  const bool emitterFirst = lights.intersect(path.o, path.d, tSurf, lh);
  if (emitterFirst) {
    const double w = path.specularChain ? 1.0 : powerHeuristic(path.prevPdf, lights.pdf(lh.light, path.prevP, path.d, lh.t));
    path.L += path.beta.cwiseProduct(lh.Le) * w;
    return shadow;
  }
  if (!hitSurface) {
    if (lights.hasEnvironment()) {
      const double w = path.specularChain ? 1.0 : powerHeuristic(path.prevPdf, lights.environmentPdf(path.d));
      path.L += (path.beta * w + path.betaSky).cwiseProduct(lights.environment(path.d));
    }
    return shadow;
  }
  const int depth = path.depth;
  const double coneWidth = path.coneWidth + path.coneSpread * tSurf;
  const SurfaceHit s = surfaceOf(c.es, path.o, path.d, rh, c.tex, coneWidth);
  const PrincipledBsdf bsdf = bsdfAt(c.es.scene(), c.tex, s);
  if (depth == 0) {
    path.albedo = bsdf.baseColor();
    path.normal = s.ns;
    path.hitDistance = tSurf;
    path.firstInstance = static_cast<int>(rh.hit.instID[0]);
  }
  const Frame frame(s.ns);
  const Vec3d wo = frame.toLocal(-path.d);
  if (wo.z() <= 0) return shadow;
  const LobePlan lp = planLobes(bsdf, path, st, lights.hasConstantSky());

  // Russian roulette as Cycles plays it: from surface hit `rouletteDepth` on, continue with
  // probability sqrt(max throughput) (sqrt: terminate later than the plain throughput would),
  // deciding before this vertex's light sample so that a dead path casts no more rays.
  const double uRoulette = sampler.next1D();
  if (depth >= st.rouletteDepth) {
    const double pContinue = std::min(1.0, std::sqrt(path.beta.maxCoeff()));
    if (uRoulette >= pContinue) return shadow;
    path.beta /= pContinue;
  }

  // Next-event estimation. The light and, below, the lobe are each chosen with the first
  // coordinate of the 2D point that then places the sample, rescaled within the choice
  // (remapWithin), as Cycles does: each light's samples and each lobe's directions stay a
  // stratified set.
  const Vec2d uLight = sampler.next2D();
  if (!lights.empty()) {
    const LightSample ls = lights.sample(s.p, uLight);
    if (ls.pdf > 0 && ls.Li.maxCoeff() > 0 && ls.wi.dot(s.ng) > 0) {
      const Vec3d wi = frame.toLocal(ls.wi);
      const double cosI = std::abs(wi.z());
      // The MIS weight needs the continuation ray's density of wi (not for delta lights).
      const bool mis = !ls.delta && lp.cont.any();
      const BsdfEval e = bsdf.evalWithPdf(wo, wi, PrincipledBsdf::Lobes{}, mis ? lp.drawn : PrincipledBsdf::Lobes{false, false}, lp.choice);
      const BsdfValue& fLobes = e.f;
      const Vec3d fAll = fLobes.sum();
      if (fAll.maxCoeff() > 0) {
        const Vec3d so = offsetOrigin(s.p, s.ng, ls.wi);
        // Emitters (rect, sphere) are opaque to light behind them, as for BSDF-sampled rays
        // (which stop at the first emitter): otherwise light behind a lamp, e.g. the sky
        // behind a rect light, would be counted by NEE alone, a bias.
        LightHit blocker;
        if (!lights.intersect(so, ls.wi, shortOfLight(ls.dist), blocker, ls.light)) {
          Vec3d f = fAll;
          if (mis) {
            const Vec3d fCont = fLobes.of(lp.cont);
            f = (fAll - fCont) + fCont * powerHeuristic(ls.pdf, e.pdf);
          }
          shadow.cast = true;
          shadow.o = so;
          shadow.d = ls.wi;
          shadow.tmax = ls.dist;
          shadow.contribution = path.beta.cwiseProduct(f).cwiseProduct(ls.Li) * (cosI / ls.pdf);
        }
      }
    }
  }
  // The last vertex under a constant sky casts one more ray, drawn from all its lobes, that
  // only looks for the sky (the sky gets no light samples).
  if (lp.skyOnly && !(lights.hasConstantSky() && lp.present.any())) return shadow;

  const Vec2d uDir = sampler.next2D();
  const BsdfSample bs = bsdf.sample(wo, uDir, lp.drawn, lp.choice, lp.skyForStuck && !lp.mixture ? lp.stuck : PrincipledBsdf::Lobes{false, false});
  if (bs.lobe == Lobe::None) return shadow;
  const Vec3d wiWorld = frame.toWorld(bs.wi);
  if (wiWorld.dot(s.ng) <= 0) return shadow;  // shading normal points below the geometry
  const double weight = std::abs(bs.wi.z()) / bs.pdf;
  const Vec3d beta = path.beta.cwiseProduct(lp.skyForStuck ? bs.lobes.of(lp.cont) : bs.f) * weight;
  path.betaSky = Vec3d::Zero();
  if (lp.skyOnly || lp.skyForStuck) {
    path.betaSky = lp.skyOnly ? beta : Vec3d(path.beta.cwiseProduct(bs.lobes.of(lp.stuck)) * weight);
    if (!path.betaSky.allFinite()) path.betaSky = Vec3d::Zero();
  }
  const bool goesOn = !lp.skyOnly && beta.allFinite() && beta.maxCoeff() > 0;
  if (!goesOn && path.betaSky.maxCoeff() <= 0) return shadow;
  path.skyOnly = !goesOn;
  path.beta = goesOn ? beta : Vec3d::Zero();
  // The bounce counts for the lobe the path goes on through: the sampled one, or the one
  // continuing lobe when a stuck lobe drew the direction.
  const Lobe through = lp.skyForStuck ? (lp.cont.diffuse ? Lobe::Diffuse : Lobe::Glossy) : bs.lobe;
  if (through == Lobe::Diffuse) ++path.diffuseBounces;
  if (through == Lobe::Glossy) ++path.glossyBounces;
  // The cone widens by the lobe it went through: a diffuse bounce by kDiffuseSpread, a glossy one
  // by twice its GGX alpha (up to that).
  path.coneWidth = coneWidth;
  path.coneSpread += through == Lobe::Diffuse ? kDiffuseSpread : std::min(kDiffuseSpread, 2 * bsdf.alpha());
  path.specularChain = false;
  path.prevPdf = bs.pdf;
  path.prevP = s.p;
  path.o = offsetOrigin(s.p, s.ng, wiWorld);
  path.d = wiWorld;
  ++path.depth;
  path.done = false;
  return shadow;
}

// The Embree ray of a shadow ray (mask, flags and ids as Embree requires).
RTCRay embreeRay(const ShadowRay& shadow) {
  RTCRay ray;
  ray.org_x = float(shadow.o.x()), ray.org_y = float(shadow.o.y()), ray.org_z = float(shadow.o.z());
  ray.dir_x = float(shadow.d.x()), ray.dir_y = float(shadow.d.y()), ray.dir_z = float(shadow.d.z());
  ray.tnear = 0.0f;
  ray.tfar = float(shortOfLight(shadow.tmax));
  ray.time = 0, ray.mask = 0xFFFFFFFFu, ray.id = 0, ray.flags = 0;
  return ray;
}

void setPacketLane(RTCRay16& p, int j, const RTCRay& r) {
  p.org_x[j] = r.org_x, p.org_y[j] = r.org_y, p.org_z[j] = r.org_z;
  p.dir_x[j] = r.dir_x, p.dir_y[j] = r.dir_y, p.dir_z[j] = r.dir_z;
  p.tnear[j] = r.tnear, p.tfar[j] = r.tfar;
  p.time[j] = r.time, p.mask[j] = r.mask, p.id[j] = r.id, p.flags[j] = r.flags;
}

// A shadow ray traced alone.
bool occluded(const EmbreeScene& es, const ShadowRay& shadow) {
  RTCRay ray = embreeRay(shadow);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcOccluded1(es.top(), &ctx, &ray);
  return ray.tfar == -std::numeric_limits<float>::infinity();
}

// A last vertex's ray towards a constant sky (PathState::skyOnly): it sees the sky unless an
// emitter or a surface is anywhere on it, which an any-hit query answers (cheaper than the
// closest hit the ray would need to be shaded).
void lookForSky(const TraceContext& c, PathState& path) {
  path.done = true;
  LightHit lh;
  if (c.lights.intersect(path.o, path.d, kInf, lh)) return;
  ShadowRay towardsSky;
  towardsSky.o = path.o, towardsSky.d = path.d;
  if (!occluded(c.es, towardsSky)) path.L += path.betaSky.cwiseProduct(c.lights.environment(path.d));
}

// The paths of one camera packet (16 lanes, the `valid` ones). The camera hits' shadow rays
// start near each other and mostly go to the same light: they go to Embree as one packet (2.9x
// the single-ray rate here). After that each path goes on alone: packets of its incoherent
// closest-hit rays were 1.4x slower than single rays, and a lockstep of all vertices' shadow
// packets 10-20 % slower overall. A lane's result is the same as if it were traced alone.
void traceLanes(const TraceContext& c, const RTCRayHit16& cameraHits, const Valid16& valid, std::array<PathState, 16>& paths,
                std::array<PixelSampler, 16>& samplers, RTCIntersectContext& shadowCtx, int64_t& rays) {
  alignas(64) RTCRay16 shadowPacket;
  Valid16 shadowValid;
  std::array<ShadowRay, 16> shadows;
  ShadowRay harmless;  // for lanes without a shadow ray: Embree's packet traversal reads them too
  harmless.d = Vec3d::UnitZ();
  harmless.tmax = 0;
  int shadowCount = 0;
  for (int j = 0; j < 16; ++j) {
    shadows[j] = ShadowRay{};
    if (valid.v[j]) {
      ++rays;
      shadows[j] = shadeVertex(c, paths[j], packetLane(cameraHits, j), samplers[j]);
    }
    shadowValid.v[j] = shadows[j].cast ? -1 : 0;
    setPacketLane(shadowPacket, j, embreeRay(shadows[j].cast ? shadows[j] : harmless));
    shadowCount += shadows[j].cast;
  }
  rays += shadowCount;
  if (shadowCount > 0) rtcOccluded16(shadowValid.v, c.es.top(), &shadowCtx, &shadowPacket);
  for (int j = 0; j < 16; ++j) {
    if (!valid.v[j]) continue;
    PathState& path = paths[j];
    if (shadowValid.v[j] && shadowPacket.tfar[j] != -std::numeric_limits<float>::infinity()) path.L += shadows[j].contribution;
    while (!path.done) {
      if (path.skyOnly) {
        ++rays;
        lookForSky(c, path);
        break;
      }
      RTCRayHit rh;
      intersect(c.es, path.o, path.d, rh);
      ++rays;
      const ShadowRay shadow = shadeVertex(c, path, rh, samplers[j]);
      if (shadow.cast) {
        ++rays;
        if (!occluded(c.es, shadow)) path.L += shadow.contribution;
      }
    }
  }
}

// Per-pixel sums of the features over the samples of the pixel's own layer: those whose first
// hit is the instance the pixel centre sees (all samples without layer ids). The other samples
// (the pixel filter's reach into a neighbouring instance) are summed apart, as colour only.
struct FeatureSums {
  const std::vector<int32_t>* layerIds = nullptr;
  std::vector<Vec3d> albedo, normal, other;
  std::vector<double> distance, lum, lum2, albedo2;
  std::vector<int> own;
  FeatureSums(size_t pixels, const std::vector<int32_t>* ids)
      : layerIds(ids && ids->size() == pixels ? ids : nullptr), albedo(pixels, Vec3d::Zero()), normal(pixels, Vec3d::Zero()),
        other(pixels, Vec3d::Zero()), distance(pixels, 0.0), lum(pixels, 0.0), lum2(pixels, 0.0), albedo2(pixels, 0.0), own(pixels, 0) {}
  void add(size_t p, const PathState& path, const Vec3d& L) {
    if (layerIds && (*layerIds)[p] != path.firstInstance) {
      other[p] += L;
      return;
    }
    albedo[p] += path.albedo, normal[p] += path.normal, distance[p] += path.hitDistance;
    albedo2[p] += path.albedo.squaredNorm();
    const double l = luminance(L);
    lum[p] += l, lum2[p] += l * l;
    ++own[p];
  }
  void write(PixelFeatures& f, int w, int h, const std::vector<int>& taken, double exposureScale) const {
    f.albedo = ImageF(w, h, 3), f.normal = ImageF(w, h, 3), f.depth = ImageF(w, h, 1), f.variance = ImageF(w, h, 1);
    f.other = ImageF(w, h, 3), f.ownShare = ImageF(w, h, 1), f.ownSamples = ImageF(w, h, 1);
    tbb::parallel_for(0, h, [&](int y) {
      for (int x = 0; x < w; ++x) {
        const size_t p = size_t(y) * w + x;
        const double n = std::max(1, own[p]), all = std::max(1, taken[p]);
        for (int c = 0; c < 3; ++c) {
          f.albedo.at(x, y, c) = own[p] ? float(albedo[p][c] / n) : 1.0f;
          f.normal.at(x, y, c) = float(normal[p][c] / n);
          f.other.at(x, y, c) = float(other[p][c] / all * exposureScale);
        }
        f.depth.at(x, y) = float(distance[p] / n);
        f.ownShare.at(x, y) = float(own[p] / all);
        f.ownSamples.at(x, y) = float(own[p]);
        const double mean = lum[p] / n;
        const double var = own[p] > 1 ? std::max(0.0, lum2[p] / n - mean * mean) / (n - 1) : 0.0;
        f.variance.at(x, y) = float(var * exposureScale * exposureScale);
      }
    });
  }
};

// Pixels with another instance id (or none) in their 3x3 neighbourhood; empty without ids.
std::vector<uint8_t> instanceEdges(const std::vector<int32_t>& ids, int w, int h) {
  if (ids.size() != size_t(w) * h) return {};
  std::vector<uint8_t> edge(ids.size(), 0);
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const int32_t id = ids[size_t(y) * w + x];
      for (int dy = -1; dy <= 1 && !edge[size_t(y) * w + x]; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int qx = x + dx, qy = y + dy;
          if (qx >= 0 && qy >= 0 && qx < w && qy < h && ids[size_t(qy) * w + qx] != id) {
            edge[size_t(y) * w + x] = 1;
            break;
          }
        }
    }
  });
  return edge;
}

// The pixels of the last round: the instance edges, the texture edges, and the pixels whose guide
// weights pool less than DenoiseSettings::poolShare of a flat region's (thin rims, small faces,
// hole walls, pixels straddling a crease), judged on the own-layer features of the main rounds.
std::vector<uint8_t> filterHardPixels(const FeatureSums& sums, const std::vector<int>& taken, const DenoiseSettings& d, int w, int h) {
  const std::vector<int32_t> noIds;
  const std::vector<int32_t>& ids = sums.layerIds ? *sums.layerIds : noIds;
  std::vector<uint8_t> hard = instanceEdges(ids, w, h);
  hard.resize(size_t(w) * h, 0);
  if (d.albedoEdge > 0)
    for (size_t p = 0; p < hard.size(); ++p) {
      const int n = sums.own[p];
      if (n < 2) continue;
      const double spread = sums.albedo2[p] / n - (sums.albedo[p] / n).squaredNorm();  // E|a|^2 - |E a|^2
      hard[p] = hard[p] || spread > d.albedoEdge * d.albedoEdge;
    }
  if (d.poolShare <= 0) return hard;
  PixelFeatures mainRounds;
  sums.write(mainRounds, w, h, taken, 1.0);
  const std::vector<float> share = poolingShare(mainRounds, ids, d);
  for (size_t p = 0; p < hard.size(); ++p) hard[p] = hard[p] || share[p] < d.poolShare;
  return hard;
}

// What all tiles of an image share while sampling: the settings, the window, and the per-pixel
// sums (each pixel written by the one tile that holds it).
struct ImageSums {
  int W = 0;                   // full image width (pixel indices of the sampler)
  int wx0 = 0, wy0 = 0, ww = 0, wh = 0;  // the rendered window
  bool adaptive = false;
  // Per pixel: the sum of its samples, of its even-numbered ones (adaptive sampling only), how
  // many it took, and whether this round samples it.
  std::vector<Vec3d> sumAll, sumEven;
  std::vector<int> taken;
  std::vector<uint8_t> toSample;
  std::unique_ptr<FeatureSums> features;  // only when asked for
};

constexpr int kTile = 16;

// Samples [roundBegin, roundEnd) of every pixel of one 16x16 tile that this round samples. Camera
// rays of a 4x4 pixel block (one sample each) go to Embree as one coherent packet. Every
// pixel's samples are summed in sample order.
void traceTile(const TraceContext& c, const FilterSampler& filter, ImageSums& sums, int tile, int roundBegin, int roundEnd,
               RTCIntersectContext& ctx, RTCIntersectContext& shadowCtx, int64_t& rays) {
  const PathTracerSettings& st = c.st;
  const Scene& scene = c.es.scene();
  const PinholeIntrinsics& k = scene.camera.intrinsics;
  const Mat3d rot = scene.camera.worldFromCam.linear();
  const Vec3d org = scene.camera.worldFromCam.translation();
  const double pixelSpread = 2.0 / (k.fx + k.fy);  // one pixel's angle at the image centre
  const int tilesX = (sums.ww + kTile - 1) / kTile;
  const int tx0 = (tile % tilesX) * kTile, ty0 = (tile / tilesX) * kTile;
  const int txEnd = std::min(tx0 + kTile, sums.ww), tyEnd = std::min(ty0 + kTile, sums.wh);
  alignas(64) RTCRayHit16 packet;
  Valid16 valid;
  std::array<PathState, 16> paths;
  std::array<Vec3d, 16> dirs, origins;
  std::array<size_t, 16> index;
  std::array<PixelSampler, 16> samplers;
  for (int by = ty0; by < tyEnd; by += 4)
    for (int bx = tx0; bx < txEnd; bx += 4) {
      int lanes = 0;
      for (int j = 0; j < 16; ++j) {
        const int lx = bx + (j & 3), ly = by + (j >> 2);
        const bool inside = lx < txEnd && ly < tyEnd;
        index[j] = inside ? size_t(ly) * sums.ww + lx : 0;
        valid.v[j] = inside && sums.toSample[index[j]] ? -1 : 0;
        lanes += valid.v[j] != 0;
      }
      if (lanes == 0) continue;
      // Lanes not sampled this round (outside the image, converged) keep a harmless ray.
      for (int j = 0; j < 16; ++j)
        if (!valid.v[j]) setPacketLane(packet, j, org, Vec3d::UnitZ());
      for (int n = roundBegin; n < roundEnd; ++n) {
        const int s = st.firstSample + n;
        for (int j = 0; j < 16; ++j) {
          if (!valid.v[j]) continue;
          const int x = sums.wx0 + bx + (j & 3), y = sums.wy0 + by + (j >> 2);
          const uint32_t pixel = static_cast<uint32_t>(y) * static_cast<uint32_t>(sums.W) + static_cast<uint32_t>(x);
          samplers[j] = PixelSampler(st.seed, pixel, static_cast<uint32_t>(s));
          const Vec2d uf = samplers[j].next2D();
          const double px = x + filter.warp1(uf.x()), py = y + filter.warp1(uf.y());
          const Vec3d pinhole = k.camRayThrough(px, py);
          if (st.apertureMm > 0) {
            // Thin lens: from a point of the lens disc towards where the pinhole ray meets the
            // focus plane z = focus.
            const Vec2d lens = concentricDisk(samplers[j].next2D()) * (0.5 * st.apertureMm);
            const Vec3d lensCam(lens.x(), lens.y(), 0.0);
            origins[j] = org + rot * lensCam;
            dirs[j] = unit(rot * (pinhole * st.focusDistanceMm - lensCam));
          } else {
            origins[j] = org;
            dirs[j] = unit(rot * pinhole);
          }
          setPacketLane(packet, j, origins[j], dirs[j]);
        }
        rtcIntersect16(valid.v, c.es.top(), &ctx, &packet);
        for (int j = 0; j < 16; ++j)
          if (valid.v[j]) paths[j] = PathState(origins[j], dirs[j]), paths[j].coneSpread = pixelSpread;
        traceLanes(c, packet, valid, paths, samplers, shadowCtx, rays);
        for (int j = 0; j < 16; ++j) {
          if (!valid.v[j]) continue;
          Vec3d L = paths[j].L;
          if (!L.allFinite()) L = Vec3d::Zero();  // a NaN sample must not poison the pixel
          const size_t p = index[j];
          sums.sumAll[p] += L;
          if (sums.adaptive && n % 2 == 0) sums.sumEven[p] += L;
          ++sums.taken[p];
          if (sums.features) sums.features->add(p, paths[j], L);
        }
      }
    }
}

// The sample counts at which the rounds end: the adaptive checkpoints (none without adaptive
// sampling), spp, then the extra round of the pixels the denoiser pools little
// (DenoiseSettings::edgeSamples), chosen on the main rounds' features.
std::vector<int> roundEndsOf(const PathTracerSettings& st, bool features, size_t& mainRounds) {
  std::vector<int> ends = st.noiseThreshold > 0 ? adaptiveCheckpoints(st.spp, st.adaptiveMinSamples) : std::vector<int>{};
  ends.push_back(st.spp);
  mainRounds = ends.size();
  if (features && st.denoise.enabled && st.denoise.edgeSamples > 1) ends.push_back(st.spp * st.denoise.edgeSamples);
  return ends;
}

// The pixels the round after `round` samples.
std::vector<uint8_t> nextToSample(const ImageSums& sums, const PathTracerSettings& st, size_t round, size_t mainRounds) {
  if (round + 1 == mainRounds) return filterHardPixels(*sums.features, sums.taken, st.denoise, sums.ww, sums.wh);
  const size_t pixelCount = sums.taken.size();
  std::vector<uint8_t> converged(pixelCount);
  tbb::parallel_for(size_t(0), pixelCount, [&](size_t p) {
    converged[p] = !sums.toSample[p] || adaptiveError(sums.sumAll[p], sums.sumEven[p], sums.taken[p]) < st.noiseThreshold;
  });
  return pixelsToSample(converged, sums.ww, sums.wh);
}

// Each pixel's mean, times the exposure.
ImageF meanImage(const ImageSums& sums, double exposureScale) {
  ImageF img(sums.ww, sums.wh, 3, 0.0f);
  tbb::parallel_for(0, sums.wh, [&](int y) {
    for (int x = 0; x < sums.ww; ++x) {
      const size_t p = size_t(y) * sums.ww + x;
      const double scale = exposureScale / std::max(1, sums.taken[p]);
      for (int ch = 0; ch < 3; ++ch) img.at(x, y, ch) = static_cast<float>(sums.sumAll[p][ch] * scale);
    }
  });
  return img;
}

}  // namespace

ImageF renderPathTraced(const EmbreeScene& es, const LightSet& lights, const TextureCache& tex, const PathTracerSettings& st,
                        PathTracerStats* stats, PixelFeatures* features) {
  const auto t0 = std::chrono::steady_clock::now();
  const PinholeIntrinsics& k = es.scene().camera.intrinsics;
  ImageSums sums;
  sums.W = k.width;
  sums.wx0 = st.windowW > 0 ? st.windowX0 : 0, sums.wy0 = st.windowW > 0 ? st.windowY0 : 0;
  sums.ww = st.windowW > 0 ? st.windowW : k.width, sums.wh = st.windowW > 0 ? st.windowH : k.height;
  const FilterSampler filter(st.filter, st.filterWidth);
  const TraceContext c{es, lights, tex, st};
  size_t mainRounds = 0;
  const std::vector<int> roundEnds = roundEndsOf(st, features != nullptr, mainRounds);
  sums.adaptive = mainRounds > 1;
  const size_t pixelCount = size_t(sums.ww) * sums.wh;
  sums.sumAll.assign(pixelCount, Vec3d::Zero());
  sums.sumEven.assign(sums.adaptive ? pixelCount : 0, Vec3d::Zero());
  sums.taken.assign(pixelCount, 0);
  sums.toSample.assign(pixelCount, 1);
  if (features) sums.features = std::make_unique<FeatureSums>(pixelCount, &features->layerIds);
  const int tiles = ((sums.ww + kTile - 1) / kTile) * ((sums.wh + kTile - 1) / kTile);
  tbb::enumerable_thread_specific<int64_t> rayCount(0);
  int roundBegin = 0;
  for (size_t round = 0; round < roundEnds.size(); ++round) {
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles), [&](const tbb::blocked_range<int>& r) {
      setTracingFloatMode();
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      // Shadow packets go without the coherent flag: with it, Embree 3.13.5's rtcOccluded16
      // hung on these scenes; without it they ran 2.9x faster than single rays.
      RTCIntersectContext shadowCtx;
      rtcInitIntersectContext(&shadowCtx);
      for (int tile = r.begin(); tile != r.end(); ++tile) traceTile(c, filter, sums, tile, roundBegin, roundEnds[round], ctx, shadowCtx, rayCount.local());
    });
    if (round + 1 < roundEnds.size()) sums.toSample = nextToSample(sums, st, round, mainRounds);
    roundBegin = roundEnds[round];
  }
  const double exposureScale = std::pow(2.0, st.exposure);
  ImageF img = meanImage(sums, exposureScale);
  if (sums.features) {
    sums.features->write(*features, sums.ww, sums.wh, sums.taken, exposureScale);
    features->spp = st.spp;
  }
  if (stats) {
    stats->rays = 0;
    for (int64_t r : rayCount) stats->rays += r;
    stats->samples = std::accumulate(sums.taken.begin(), sums.taken.end(), int64_t(0));
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return img;
}

}  // namespace binsynth
