#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <cmath>
#include <tuple>
#include <vector>

#include "render/adaptive_sampling.h"
#include "render/bsdf.h"
#include "render/ground_truth.h"
#include "render/light_set.h"
#include "render/path_tracer.h"
#include "render/sampler.h"
#include "render/sampling.h"
#include "render/spherical_rect.h"
#include "test_scenes.h"

namespace binsynth {
using namespace test;

namespace {
struct Rendered {
  ImageF img;
  GroundTruth gt;
};

Rendered renderScene(const Scene& s, const PathTracerSettings& st) {
  EmbreeDevice dev;
  EmbreeScene es(dev, s);
  const LightSet lights(s.lights);
  const TextureCache tex(s);
  Rendered r;
  r.img = renderPathTraced(es, lights, tex, st);
  tracePrimary(es, r.gt);
  return r;
}

Material lambert(double albedo) {
  Material m;
  m.baseColor = Vec3f::Constant(float(albedo));
  m.specular = 0;
  m.metallic = 0;
  return m;
}

// A Lambertian (albedo 0.7) plane z = 500 facing the camera at the origin, for closed forms.
Scene lambertPlaneFacingTheCamera() {
  Scene s = emptySceneAtOrigin(smallIntrinsics(40, 30, 40));
  s.materials[0] = lambert(0.7);
  const int plane = addModel(s, makePlane(2000, 2000));
  s.addInstance("plane", plane, pose({0, 0, 500}, 180, Vec3d::UnitX()), 0);
  return s;
}

// Direct light only, sampled at the pixel centres.
PathTracerSettings directLightAtPixelCentres(int spp) {
  PathTracerSettings st;
  st.spp = spp;
  st.maxBounces = 0;
  st.filter = PixelFilter::Box;
  st.filterWidth = 1e-6;
  return st;
}
}  // namespace

TEST(PathTracer, WhiteFurnace) {
  Scene s = emptySceneAtOrigin(smallIntrinsics(48, 36, 60));
  s.materials[0] = lambert(1.0);
  const int sphere = addModel(s, makeSphere(40, 24, 48));
  s.addInstance("sphere", sphere, pose({0, 0, 200}), 0);
  Light env;
  env.type = LightType::Environment;
  env.intensity = 1.0;
  s.lights.push_back(env);
  PathTracerSettings st;
  st.spp = 64;
  st.maxBounces = st.maxDiffuseBounces = st.maxGlossyBounces = 256;
  const Rendered r = renderScene(s, st);
  double sum = 0, worst = 0;
  int n = 0;
  for (int y = 0; y < r.img.height; ++y)
    for (int x = 0; x < r.img.width; ++x) {
      const double v = r.img.at(x, y, 1);
      if (r.gt.instance[r.gt.index(x, y)] == 0) {
        sum += v;
        ++n;
        worst = std::max(worst, std::abs(v - 1.0));
      } else {
        bool nearObject = false;  // the pixel filter reaches 0.75 px: stay 2 px away
        for (int dy = -2; dy <= 2; ++dy)
          for (int dx = -2; dx <= 2; ++dx) {
            const int xx = std::clamp(x + dx, 0, r.img.width - 1), yy = std::clamp(y + dy, 0, r.img.height - 1);
            nearObject = nearObject || r.gt.instance[r.gt.index(xx, yy)] == 0;
          }
        if (!nearObject) {
          EXPECT_NEAR(v, 1.0, 1e-6) << "background is the environment itself";
        }
      }
    }
  ASSERT_GT(n, 100);
  EXPECT_NEAR(sum / n, 1.0, 0.01) << "energy is conserved: the object vanishes in the furnace";
  EXPECT_LT(worst, 0.25) << "per-pixel noise at 64 spp";
}

// Midpoint rule over the upper hemisphere in (theta, phi), nT x nP cells: fn(w, phi, dOmega)
// for each cell's centre direction w (z up) and its solid angle.
template <class Fn>
void forHemisphereCells(int nT, int nP, Fn&& fn) {
  for (int i = 0; i < nT; ++i)
    for (int j = 0; j < nP; ++j) {
      const double th = 0.5 * kPi * (i + 0.5) / nT, phi = 2 * kPi * (j + 0.5) / nP, sn = std::sin(th);
      fn(Vec3d(sn * std::cos(phi), sn * std::sin(phi), std::cos(th)), phi, sn * (0.5 * kPi / nT) * (2 * kPi / nP));
    }
}

TEST(PathTracer, GgxPdfIntegratesToOneAndMatchesSampling) {
  for (double rough : {0.2, 0.5, 0.9}) {
    for (double thetaO : {0.1, 0.8, 1.3}) {
      const PrincipledBsdf bsdf(Vec3d(0.5, 0.5, 0.5), rough, 1.0, 1.5, 1.0);  // metal: glossy lobe only
      const Vec3d wo(std::sin(thetaO), 0, std::cos(thetaO));
      // Normalisation of the distribution of normals and of visible normals (exactly 1).
      // Midpoint rule in (theta, phi): fine in theta, as D peaks within ~alpha of the normal.
      const int nT = 2000, nP = 1200;
      double dInt = 0, vndfInt = 0;
      forHemisphereCells(nT, nP, [&](const Vec3d& h, double, double dw) {
        dInt += bsdf.ggxD(h) * h.z() * dw;
        vndfInt += bsdf.visibleNormalPdf(wo, h) * dw;
      });
      EXPECT_NEAR(dInt, 1.0, 0.01) << "roughness " << rough;
      EXPECT_NEAR(vndfInt, 1.0, 0.01) << "roughness " << rough << " theta_o " << thetaO;
      // The pdf of reflected directions over the upper hemisphere integrates to the share of
      // samples that do not reflect below the horizon (those are discarded by sample()).
      double integral = 0;
      std::vector<double> binPdf(10 * 20, 0.0);
      forHemisphereCells(nT, nP, [&](const Vec3d& wi, double phi, double dw) {
        const double p = bsdf.pdf(wo, wi) * dw;
        integral += p;
        binPdf[std::min(9, int(wi.z() * 10)) * 20 + std::min(19, int(phi / (2 * kPi) * 20))] += p;
      });
      // Chi-square of 200k samples against the same bins.
      const int N = 200000;
      std::vector<double> counts(200, 0.0);
      int above = 0;
      for (int k = 0; k < N; ++k) {
        PixelSampler sm(7, uint32_t(k % 1000), uint32_t(k / 1000));
        const BsdfSample bs = bsdf.sample(wo, sm.next2D());
        if (bs.lobe == Lobe::None) continue;
        ++above;
        double phi = std::atan2(bs.wi.y(), bs.wi.x());
        if (phi < 0) phi += 2 * kPi;
        counts[std::min(9, int(bs.wi.z() * 10)) * 20 + std::min(19, int(phi / (2 * kPi) * 20))] += 1;
      }
      EXPECT_NEAR(integral, double(above) / N, 0.01) << "roughness " << rough << " theta_o " << thetaO;
      if (rough < 0.3) {
        EXPECT_GT(integral, 0.97);
      }
      double chi2 = 0;
      int dof = 0;
      for (int b = 0; b < 200; ++b) {
        const double expected = binPdf[b] * N;
        if (expected < 5) continue;
        chi2 += (counts[b] - expected) * (counts[b] - expected) / expected;
        ++dof;
      }
      // Mean dof, sd sqrt(2 dof): 6 sd is a failure of sampling or pdf, not chance. (The numeric
      // bin integral has a small error of its own, hence not 3 sd.)
      EXPECT_LT(chi2, dof + 6 * std::sqrt(2.0 * dof)) << "roughness " << rough << " theta_o " << thetaO << " dof " << dof;
    }
  }
}

TEST(PathTracer, EvalMatchesPdfTimesWeightForSampledDirections) {
  const PrincipledBsdf bsdf(Vec3d(0.6, 0.4, 0.2), 0.4, 0.0, 1.5, 1.0);
  const Vec3d wo = Vec3d(0.3, 0.1, 0.9).normalized();
  for (int k = 0; k < 1000; ++k) {
    PixelSampler sm(3, 1, uint32_t(k));
    const BsdfSample bs = bsdf.sample(wo, sm.next2D());
    if (bs.lobe == Lobe::None) continue;
    EXPECT_NEAR(bs.pdf, bsdf.pdf(wo, bs.wi), 1e-9);
    EXPECT_LT((bs.f - bsdf.eval(wo, bs.wi)).norm(), 1e-12);
    // Reciprocity.
    EXPECT_LT((bsdf.eval(wo, bs.wi) - bsdf.eval(bs.wi, wo)).norm(), 1e-9 * (1 + bsdf.eval(wo, bs.wi).norm()));
    // evalWithPdf shares the half vector between value and density: both as computed alone.
    using L = PrincipledBsdf::Lobes;
    for (const L fl : {L{true, true}, L{true, false}, L{false, true}})
      for (const L pl : {L{true, true}, L{true, false}, L{false, true}, L{false, false}}) {
        const BsdfEval e = bsdf.evalWithPdf(wo, bs.wi, fl, pl);
        EXPECT_EQ(e.pdf, bsdf.pdf(wo, bs.wi, pl));
        EXPECT_EQ(e.f.sum(), bsdf.evalLobes(wo, bs.wi, fl).sum());
      }
    // Sampling one lobe while also evaluating the other (a lobe over its bounce limit): the
    // sample is the same, and the other lobe's value is eval's, bit for bit.
    for (const L only : {L{true, false}, L{false, true}}) {
      const L other{!only.diffuse, !only.glossy};
      PixelSampler s1(5, 2, uint32_t(k)), s2(5, 2, uint32_t(k));
      const BsdfSample plain = bsdf.sample(wo, s1.next2D(), only), both = bsdf.sample(wo, s2.next2D(), only, LobeChoice{}, other);
      ASSERT_EQ(plain.lobe, both.lobe);
      if (plain.lobe == Lobe::None) continue;
      EXPECT_EQ(plain.wi, both.wi);
      EXPECT_EQ(plain.pdf, both.pdf);
      EXPECT_EQ(plain.f, both.f);
      EXPECT_EQ(both.lobes.of(other), bsdf.eval(wo, both.wi, other));
      EXPECT_EQ(both.lobes.of(only), both.f);
    }
    // A lobe choice with other weights (a stuck lobe's quarter share), on a dark base whose
    // glossy pick is inside the clamp: the sample's density is pdf()'s with that choice, its
    // per-lobe values are eval's, and its glossy pick follows the weighted albedo estimates.
    const PrincipledBsdf dark(Vec3d(0.06, 0.05, 0.04), 0.4, 0.0, 1.5, 1.0);
    for (const LobeChoice ch : {LobeChoice{1.0, 0.25}, LobeChoice{0.25, 1.0}}) {
      PixelSampler s1(5, 2, uint32_t(k));
      const BsdfSample cs = dark.sample(wo, s1.next2D(), L{}, ch);
      if (cs.lobe == Lobe::None) continue;
      EXPECT_NEAR(cs.pdf, dark.pdf(wo, cs.wi, L{}, ch), 1e-12 * cs.pdf);
      EXPECT_NE(cs.pdf, dark.pdf(wo, cs.wi));
      EXPECT_EQ(cs.lobes.diffuse, dark.evalLobes(wo, cs.wi, L{true, false}).diffuse);
      EXPECT_EQ(cs.lobes.glossy, dark.evalLobes(wo, cs.wi, L{false, true}).glossy);
      EXPECT_EQ(cs.f, cs.lobes.sum());
      const double pg = dark.specularProbability(wo), fs = luminance(dark.fresnel(wo.z()));
      ASSERT_GT(pg, 0.2);
      ASSERT_LT(pg, 0.8);
      const double fd = fs * (1 - pg) / pg;  // the default pick is fs / (fs + fd)
      EXPECT_NEAR(dark.specularProbability(wo, ch), std::clamp(ch.glossy * fs / (ch.glossy * fs + ch.diffuse * fd), 0.1, 0.9), 1e-12);
    }
  }
}

// The closed-form construction against numbers it does not use: the area integral of
// cos / r^2 over the rectangle (a 600 x 600 midpoint rule), from above the centre, off to a
// side, beyond a corner and nearly in the plane; and the samples' share that falls on the left
// half against that half's own solid angle (uniform in solid angle means proportional to it).
TEST(PathTracer, SphericalRectSolidAngleAndSamplesMatchTheAreaIntegral) {
  const Vec3d corner(-30, -20, 0), ex(60, 0, 0), ey(0, 40, 0);
  const Vec3d from[] = {{0, 0, 50}, {45, 10, 20}, {-80, -70, 15}, {10, 5, -300}, {200, 0, 2}};
  for (const Vec3d& o : from) {
    double integral = 0;
    constexpr int kN = 600;
    for (int i = 0; i < kN; ++i)
      for (int j = 0; j < kN; ++j) {
        const Vec3d p = corner + (i + 0.5) / kN * ex + (j + 0.5) / kN * ey;
        const Vec3d d = p - o;
        integral += std::abs(d.z()) / std::pow(d.norm(), 3) * (60.0 * 40.0 / (kN * kN));
      }
    const SphericalRect sr(o, corner, ex, ey);
    EXPECT_NEAR(sr.solidAngle(), integral, 1e-5 * integral) << o.transpose();
    // The same rectangle given from its opposite corner with swapped edges.
    EXPECT_NEAR(SphericalRect(o, corner + ex + ey, -ey, -ex).solidAngle(), sr.solidAngle(), 1e-12) << o.transpose();
    const double leftHalf = SphericalRect(o, corner, 0.5 * ex, ey).solidAngle();
    int left = 0, onRect = 0;
    constexpr int kU = 200;
    for (int i = 0; i < kU; ++i)
      for (int j = 0; j < kU; ++j) {
        const Vec3d p = sr.sample(Vec2d((i + 0.5) / kU, (j + 0.5) / kU));
        const Vec3d q = p - corner;
        onRect += std::abs(q.z()) < 1e-9 && q.x() > -1e-9 && q.x() < 60 + 1e-9 && q.y() > -1e-9 && q.y() < 40 + 1e-9;
        left += q.x() < 30;
      }
    EXPECT_EQ(onRect, kU * kU) << o.transpose();
    EXPECT_NEAR(double(left) / (kU * kU), leftHalf / sr.solidAngle(), 2.0 / kU) << o.transpose();
  }
  // Seen from its own plane it subtends nothing.
  EXPECT_EQ(SphericalRect(Vec3d(100, 0, 0), corner, ex, ey).solidAngle(), 0.0);
}

TEST(PathTracer, LambertPlaneUnderPointLightMatchesClosedForm) {
  Scene s = lambertPlaneFacingTheCamera();
  Light pl;
  pl.type = LightType::Point;
  pl.position = Vec3d(100, -50, 100);
  pl.intensity = 3.0;  // W/sr
  s.lights.push_back(pl);
  const Rendered r = renderScene(s, directLightAtPixelCentres(4));
  const PinholeIntrinsics& k = s.camera.intrinsics;
  for (auto [x, y] : {std::pair{3, 4}, {20, 15}, {35, 27}, {10, 25}}) {
    const Vec3d p = k.camRayThrough(x, y) * 500.0;  // on the plane z = 500
    const Vec3d toL = pl.position - p;
    const double r2m = toL.squaredNorm() * 1e-6, cosT = toL.normalized().dot(Vec3d(0, 0, -1));
    const double expected = 0.7 / kPi * pl.intensity * cosT / r2m;
    EXPECT_NEAR(r.img.at(x, y, 0), expected, 1e-4 * expected) << x << "," << y;
  }
}

namespace {
// Irradiance / radiance (sr) at a point from a parallel emitting rectangle [x0, x1] x [y0, y1]
// at height h above it (coordinates relative to the point's foot): the integral of
// cos cos' / r^2 = h^2 / r^4 over the rectangle, from the closed form for a rectangle with a
// corner above the point, combined with signs.
double parallelRectIrradiance(double x0, double x1, double y0, double y1, double h) {
  const auto corner = [h](double X, double Y) {
    const double a = std::abs(X) / h, b = std::abs(Y) / h, sa = std::sqrt(1 + a * a), sb = std::sqrt(1 + b * b);
    const double sign = (X < 0) != (Y < 0) ? -1.0 : 1.0;
    return sign * 0.5 * (a / sa * std::atan(b / sa) + b / sb * std::atan(a / sb));
  };
  return corner(x1, y1) - corner(x0, y1) - corner(x1, y0) + corner(x0, y0);
}
}  // namespace

TEST(PathTracer, LambertPlaneUnderRectLightMatchesClosedForm) {
  // A rect light's `intensity` is its emitted radiance: the reflected radiance of a Lambertian
  // plane is albedo / pi x L x the integral above (the benchmark against Cycles relies on it).
  Scene s = lambertPlaneFacingTheCamera();
  Light rl;
  rl.type = LightType::Rect;
  rl.position = Vec3d(200, 20, 100);  // beside the view, facing the plane 400 mm away
  rl.direction = Vec3d(0, 0, 1);
  rl.uAxis = Vec3d(1, 0, 0), rl.vAxis = Vec3d(0, 1, 0);
  rl.size = Vec2d(150, 100);
  rl.intensity = 5.0;
  s.lights.push_back(rl);
  const Rendered r = renderScene(s, directLightAtPixelCentres(256));
  const PinholeIntrinsics& k = s.camera.intrinsics;
  for (auto [x, y] : {std::pair{3, 4}, {20, 15}, {35, 27}, {10, 25}}) {
    const Vec3d p = k.camRayThrough(x, y) * 500.0;  // on the plane z = 500
    const double x0 = rl.position.x() - 75 - p.x(), y0 = rl.position.y() - 50 - p.y();
    const double expected = 0.7 / kPi * rl.intensity * parallelRectIrradiance(x0, x0 + 150, y0, y0 + 100, 400);
    EXPECT_NEAR(r.img.at(x, y, 0), expected, 5e-3 * expected) << x << "," << y;
  }
}

TEST(PathTracer, AreaLightNeeAndBsdfSamplingAgree) {
  // Direct light at a point under a rect light, estimated by light sampling only and by BSDF
  // sampling only (rays that hit the emitter); both are unbiased, so they must agree.
  const LightSet lights({downwardRectLight(Vec3d(30, 10, 200), Vec2d(150, 80), 2.0)});
  for (double rough : {0.3, 1.0}) {
    const PrincipledBsdf bsdf(Vec3d(0.5, 0.6, 0.7), rough, 0.0, 1.5, 1.0);
    const Vec3d x(0, 0, 0), wo = Vec3d(0.5, 0.2, 0.8).normalized();  // local frame = world, n = +z
    const int N = 400000;
    double nee = 0, bsdfEst = 0, mis = 0;
    for (int k = 0; k < N; ++k) {
      PixelSampler sm(11, 5, uint32_t(k));
      const Vec2d ul = sm.next2D(), ud = sm.next2D();
      const LightSample ls = lights.sample(x, ul);
      double fromLight = 0;
      if (ls.pdf > 0) fromLight = luminance(bsdf.eval(wo, ls.wi).cwiseProduct(ls.Li)) * ls.wi.z() / ls.pdf;
      nee += fromLight;
      const BsdfSample bs = bsdf.sample(wo, ud);
      double fromBsdf = 0, wB = 0;
      LightHit hit;
      if (bs.lobe != Lobe::None && lights.intersect(x, bs.wi, 1e30, hit)) {
        fromBsdf = luminance(bs.f.cwiseProduct(hit.Le)) * bs.wi.z() / bs.pdf;
        wB = powerHeuristic(bs.pdf, lights.pdf(hit.light, x, bs.wi, hit.t));
      }
      bsdfEst += fromBsdf;
      const double wL = ls.pdf > 0 ? powerHeuristic(ls.pdf, bsdf.pdf(wo, ls.wi)) : 0;
      mis += wL * fromLight + wB * fromBsdf;
    }
    nee /= N, bsdfEst /= N, mis /= N;
    EXPECT_GT(nee, 0.01);
    EXPECT_NEAR(bsdfEst / nee, 1.0, 0.02) << "roughness " << rough;
    EXPECT_NEAR(mis / nee, 1.0, 0.01) << "roughness " << rough;
  }
}

TEST(PathTracer, ImageDoesNotDependOnTheLightSelection) {
  // A Lambert floor under a large rect light that hides much of a bright sky. The light choice
  // probabilities (power-based vs uniform) change only the noise; a bias (e.g. NEE counting sky
  // behind the lamp, which BSDF-sampled rays cannot see) changes the mean.
  Scene s = emptySceneAtOrigin(smallIntrinsics(32, 24, 40));
  s.camera.worldFromCam = worldFromCamLookAt(Vec3d(0, 0, 60), Vec3d::Zero(), Vec3d(0, 1, 0));
  s.materials[0] = lambert(0.8);
  const int plane = addModel(s, makePlane(400, 400));
  s.addInstance("floor", plane, Rigid3d::Identity(), 0);
  const Light rect = downwardRectLight(Vec3d(0, 0, 80), Vec2d(200, 200), 0.5);
  Light env;
  env.type = LightType::Environment;
  env.intensity = 2.0;
  s.lights = {rect, env};
  EmbreeDevice dev;
  EmbreeScene es(dev, s);
  const TextureCache tex(s);
  PathTracerSettings st;
  st.spp = 256;
  st.maxBounces = 1;
  double mean[2] = {0, 0};
  int i = 0;
  for (LightSelection sel : {LightSelection::Power, LightSelection::Uniform}) {
    const LightSet lights(s.lights, Vec3d::Zero(), sel);
    const ImageF img = renderPathTraced(es, lights, tex, st);
    for (float v : img.pixels) mean[i] += v;
    mean[i] /= img.pixels.size();
    ++i;
  }
  EXPECT_GT(mean[0], 0.05);
  EXPECT_NEAR(mean[0] / mean[1], 1.0, 0.01);
}

// A glossy plastic floor with no glossy bounce left (BlenderProc's glossy_bounces: 0) under a
// constant sky: its glossy lobe sees the sky only through the continuation ray, which is then
// drawn from both lobes from 16 spp on, from the diffuse lobe alone below (render/path_tracer.cpp,
// LobePlan): both are checked, the second as the mean of 256 renders at 8 spp; and the same with
// the diffuse lobe stuck instead. One bounce: each
// pixel is the sky times the BSDF's directional albedo, integrated here by quadrature. With a
// rect light added, whose next-event weights must use the continuation's density, the images
// add up.
TEST(PathTracer, AStuckGlossyLobeSeesTheSkyAndTheLightsAddUp) {
  Scene s = emptySceneAtOrigin(smallIntrinsics(24, 18, 30));
  s.camera.worldFromCam = worldFromCamLookAt(Vec3d(0, -70, 40), Vec3d::Zero(), Vec3d(0, 0, 1));
  Material plastic;
  plastic.baseColor = Vec3f(0.08f, 0.1f, 0.3f), plastic.roughness = 0.5f, plastic.specular = 1.0f;
  s.materials[0] = plastic;
  s.addInstance("floor", addModel(s, makePlane(4000, 4000)), Rigid3d::Identity(), 0);
  Light env;
  env.type = LightType::Environment;
  env.intensity = 1.0;
  const Light rect = downwardRectLight(Vec3d(0, 0, 60), Vec2d(80, 80), 2.0);
  PathTracerSettings st;
  st.maxBounces = 1;
  st.filterWidth = 0.01;  // the pixel centre's direction, as in the quadrature below
  EmbreeDevice dev;
  const EmbreeScene es(dev, s);
  const TextureCache tex(s);
  const auto renderWith = [&](const std::vector<Light>& ls) {  // the mean over seeds
    const int renders = st.spp < 16 ? 256 : 1;
    ImageF mean;
    for (int seed = 0; seed < renders; ++seed) {
      PathTracerSettings one = st;
      one.seed = seed;
      const ImageF img = renderPathTraced(es, LightSet(ls), tex, one);
      if (seed == 0) mean = ImageF(img.width, img.height, 3, 0.0f);
      for (size_t i = 0; i < img.pixels.size(); ++i) mean.pixels[i] += img.pixels[i] / renders;
    }
    return mean;
  };
  // Per pixel, the luminance of the integral of f cos over the hemisphere (the camera ray of the
  // pixel centre, at integer coordinates; floor frame = world, n = +z).
  const PrincipledBsdf bsdf(plastic.baseColor.cast<double>(), plastic.roughness, 0.0, plastic.ior, plastic.specular);
  const PinholeIntrinsics& k = s.camera.intrinsics;
  std::vector<double> albedo(size_t(k.width) * k.height, 0.0);
  for (int y = 0; y < k.height; ++y)
    for (int x = 0; x < k.width; ++x) {
      const Vec3d wo = -(s.camera.worldFromCam.linear() * k.camRayThrough(x, y)).normalized();
      forHemisphereCells(256, 256, [&](const Vec3d& wi, double, double dw) {
        albedo[size_t(y) * k.width + x] += luminance(bsdf.eval(wo, wi)) * wi.z() * dw;
      });
    }
  // The glossy lobe stuck (both estimators), then the diffuse one (diffuse_bounces: 0, one glossy
  // bounce; the mixture only).
  for (const auto& [spp, diffuseBounces, glossyBounces] : {std::tuple{512, 1, 0}, std::tuple{8, 1, 0}, std::tuple{512, 0, 1}}) {
    st.spp = spp;
    st.maxDiffuseBounces = diffuseBounces, st.maxGlossyBounces = glossyBounces;
    // The lamp hides some sky (emitters are opaque): the sum is checked against the sky seen
    // past the same lamp switched off.
    Light darkRect = rect;
    darkRect.intensity = 0;
    const ImageF sky = renderWith({env}), skyPastLamp = renderWith({darkRect, env}), lamp = renderWith({rect}), both = renderWith({rect, env});
    double got = 0, want = 0, sumSky = 0, sumLamp = 0, sumBoth = 0;
    for (int y = 0; y < k.height; ++y)
      for (int x = 0; x < k.width; ++x) {
        const auto lum = [&](const ImageF& im) { return luminance(Vec3d(im.at(x, y, 0), im.at(x, y, 1), im.at(x, y, 2))); };
        got += lum(sky), want += albedo[size_t(y) * k.width + x] * env.intensity;
        sumSky += lum(skyPastLamp), sumLamp += lum(lamp), sumBoth += lum(both);
      }
    std::printf("%d spp, %d diffuse / %d glossy bounces: sky / quadrature %.5f, both / (sky + lamp) %.5f, lamp / sky %.3f\n", spp,
                diffuseBounces, glossyBounces, got / want, sumBoth / (sumSky + sumLamp), sumLamp / sumSky);
    EXPECT_NEAR(got / want, 1.0, 0.005) << spp << " spp, " << diffuseBounces << " diffuse bounces";
    EXPECT_GT(sumLamp, 0.3 * sumSky);
    EXPECT_NEAR(sumBoth / (sumSky + sumLamp), 1.0, 0.001) << spp << " spp";  // same seeds: nearly exact
  }
}

// A sphere lit by a point light in a constant sky.
static Scene sphereUnderPointLight(double skyIntensity) {
  Scene s = emptySceneAtOrigin(smallIntrinsics(40, 30, 40));
  const int sphere = addModel(s, makeSphere(30));
  s.addInstance("a", sphere, pose({0, 0, 200}), 0);
  Light env;
  env.type = LightType::Environment;
  env.intensity = skyIntensity;
  Light pt;
  pt.position = Vec3d(100, -100, 0);
  s.lights = {env, pt};
  return s;
}

TEST(PathTracer, SameImageOnOneAndTwoThreads) {
  const Scene s = sphereUnderPointLight(0.5);
  PathTracerSettings st;
  st.spp = 8;
  Rendered a, b;
  tbb::task_arena(1).execute([&] { a = renderScene(s, st); });
  tbb::task_arena(2).execute([&] { b = renderScene(s, st); });
  EXPECT_EQ(a.img.pixels, b.img.pixels);
}

TEST(PathTracer, AWindowIsACropOfTheFullImage) {
  // Camera rays and their shadow rays are traced as 4x4-pixel packets; a window shifted by
  // (13, 10) groups other pixels into packets. Every pixel must still be the same, bit for bit.
  const Scene s = sphereUnderPointLight(0.5);
  PathTracerSettings st;
  st.spp = 4;
  const Rendered full = renderScene(s, st);
  st.windowX0 = 13, st.windowY0 = 10, st.windowW = 13, st.windowH = 9;  // around the sphere
  const Rendered win = renderScene(s, st);
  ASSERT_EQ(win.img.width, 13);
  int onSphere = 0;
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 13; ++x) {
      for (int c = 0; c < 3; ++c) ASSERT_EQ(win.img.at(x, y, c), full.img.at(x + 13, y + 10, c)) << x << "," << y;
      onSphere += full.gt.depth[full.gt.index(x + 13, y + 10)] > 0;
    }
  EXPECT_GT(onSphere, 20);
}

TEST(PathTracer, AdaptiveSamplingKeepsTheNeighboursOfUnconvergedPixels) {
  // 5x4 image, all converged but (0, 0) and (3, 2): those and their 3x3 neighbours go on.
  std::vector<uint8_t> converged(20, 1);
  converged[0] = converged[2 * 5 + 3] = 0;
  const std::vector<uint8_t> active = pixelsToSample(converged, 5, 4);
  const std::vector<uint8_t> expected = {1, 1, 0, 0, 0,  //
                                         1, 1, 1, 1, 1,  //
                                         0, 0, 1, 1, 1,  //
                                         0, 0, 1, 1, 1};
  EXPECT_EQ(active, expected);
  EXPECT_EQ(adaptiveCheckpoints(50, 7), (std::vector<int>{8, 12, 16, 20, 24, 28, 32, 36, 40, 44, 48}));
  EXPECT_EQ(adaptiveCheckpoints(16, 1), (std::vector<int>{4, 8, 12}));
  // Cycles' error: identical even and odd halves have none.
  EXPECT_EQ(adaptiveError(Vec3d(4, 4, 4), Vec3d(2, 2, 2), 4), 0.0);
  EXPECT_GT(adaptiveError(Vec3d(4, 4, 4), Vec3d(4, 4, 4), 4), 0.5);
}

TEST(PathTracer, AdaptiveSamplingStopsConvergedPixelsWithoutBias) {
  // A sphere under a point light in a dim sky: sky pixels converge at once, lit ones later.
  Scene s = sphereUnderPointLight(0.3);
  s.materials[0] = lambert(0.6);
  EmbreeDevice dev;
  EmbreeScene es(dev, s);
  const LightSet lights(s.lights);
  const TextureCache tex(s);
  PathTracerSettings fixed;
  fixed.spp = 256;
  PathTracerSettings adaptive = fixed;
  adaptive.noiseThreshold = 0.01;
  PathTracerStats fs, as;
  const ImageF a = renderPathTraced(es, lights, tex, fixed, &fs);
  ImageF b, c;
  tbb::task_arena(1).execute([&] { b = renderPathTraced(es, lights, tex, adaptive, &as); });
  tbb::task_arena(2).execute([&] { c = renderPathTraced(es, lights, tex, adaptive); });
  EXPECT_EQ(b.pixels, c.pixels);                       // thread-count independent
  EXPECT_EQ(fs.samples, int64_t(40) * 30 * 256);       // fixed: every pixel gets spp
  EXPECT_LT(as.samples, fs.samples * 3 / 4);           // converged pixels stopped early
  EXPECT_GE(as.samples, int64_t(40) * 30 * 16);        // never below the minimum (sqrt(256))
  double ma = 0, mb = 0, worst = 0, brightest = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    ma += a.pixels[i], mb += b.pixels[i];
    worst = std::max(worst, double(std::abs(a.pixels[i] - b.pixels[i])));
    brightest = std::max(brightest, double(a.pixels[i]));
  }
  EXPECT_NEAR(mb / ma, 1.0, 0.01);
  EXPECT_LT(worst, 0.1 * brightest) << "brightest " << brightest;  // remaining noise only
}

}  // namespace binsynth

namespace binsynth {
namespace {

// The line spread of a white/black edge (white where x < 0) on a plane at depth z, rendered at
// focus `focus` with aperture `aperture`: its variance in px^2, from the mean profile over rows.
double edgeSpreadVariance(double z, double aperture, double focus) {
  const PinholeIntrinsics k = smallIntrinsics(64, 12, 600);
  Scene s = emptySceneAtOrigin(k);
  s.materials[0] = lambert(0.9);
  const int black = s.addMaterial(lambert(0.0));
  const int half = addModel(s, makePlane(2 * z, 2 * z));
  s.addInstance("white", half, pose({-z, 0, z}, 180, Vec3d::UnitX()), 0);
  s.addInstance("black", half, pose({z, 0, z}, 180, Vec3d::UnitX()), black);
  Light env;
  env.type = LightType::Environment;
  env.intensity = 1.0;
  s.lights.push_back(env);
  PathTracerSettings st;
  st.spp = 256;
  st.maxBounces = 1;
  st.apertureMm = aperture;
  st.focusDistanceMm = focus;
  const ImageF img = renderScene(s, st).img;
  std::vector<double> profile(k.width, 0.0);
  for (int y = 0; y < k.height; ++y)
    for (int x = 0; x < k.width; ++x) profile[x] += img.at(x, y, 1) / k.height;
  const double hi = profile.front(), lo = profile.back();
  double sum = 0, mean = 0, var = 0;
  std::vector<double> lsf(k.width - 1);
  for (int x = 0; x + 1 < k.width; ++x) lsf[x] = (profile[x] - profile[x + 1]) / (hi - lo), sum += lsf[x];
  for (int x = 0; x + 1 < k.width; ++x) mean += lsf[x] * (x + 0.5) / sum;
  for (int x = 0; x + 1 < k.width; ++x) var += lsf[x] * (x + 0.5 - mean) * (x + 0.5 - mean) / sum;
  return var;
}

TEST(PathTracer, ThinLensBlursByTheCircleOfConfusion) {
  const double pinhole = edgeSpreadVariance(300, 0, 300);
  // In focus, the lens changes nothing measurable: the edge is as sharp as the pinhole's.
  EXPECT_NEAR(edgeSpreadVariance(300, 8, 300), pinhole, 0.05);
  // 10 cm behind the focus: a disc of diameter f A |1/z - 1/z_f| = 600 * 8 * (1/300 - 1/400) =
  // 4 px. A uniform disc of radius r spreads a line with variance r^2 / 4 (= 1 px^2 here), on
  // top of the pixel filter's.
  const double r = 0.5 * 600 * 8 * (1.0 / 300 - 1.0 / 400);
  const double measured = std::sqrt(4 * (edgeSpreadVariance(400, 8, 300) - pinhole));
  EXPECT_NEAR(measured, r, 0.1 * r);
  // Twice the aperture, twice the circle.
  const double wide = std::sqrt(4 * (edgeSpreadVariance(400, 16, 300) - pinhole));
  EXPECT_NEAR(wide, 2 * r, 0.2 * r);
}

}  // namespace
}  // namespace binsynth
