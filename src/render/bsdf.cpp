#include "render/bsdf.h"

#include <algorithm>
#include <cmath>

#include "core/sin_cos.h"
#include "render/sampling.h"

namespace binsynth {

double dielectricFresnel(double cosThetaI, double eta, double invEta2) {
  cosThetaI = std::clamp(cosThetaI, 0.0, 1.0);
  const double sin2T = (1 - cosThetaI * cosThetaI) * invEta2;
  if (sin2T >= 1) return 1.0;
  const double cosT = std::sqrt(1 - sin2T);
  // rs = a / b, rp = c / d, over one division: this runs several times per path vertex.
  const double a = cosThetaI - eta * cosT, b = cosThetaI + eta * cosT;
  const double c = eta * cosThetaI - cosT, d = eta * cosThetaI + cosT;
  const double bd = b * d;
  return bd > 0 ? 0.5 * ((a * d) * (a * d) + (c * b) * (c * b)) / (bd * bd) : 1.0;
}

PrincipledBsdf::PrincipledBsdf(const Vec3d& baseColor, double roughness, double metallic, double ior, double specular)
    : diffuse_(baseColor * (1 - metallic)),
      f0_(baseColor),
      alpha_(std::max(1e-3, roughness * roughness)),
      metallic_(metallic),
      ior_(ior),
      invIor2_(1 / (ior * ior)),
      specular_(specular) {}

Vec3d PrincipledBsdf::fresnel(double c) const {
  Vec3d f = Vec3d::Zero();
  if (metallic_ < 1) f.setConstant((1 - metallic_) * specular_ * dielectricFresnel(c, ior_, invIor2_));
  if (metallic_ > 0) {
    const double x = 1 - std::clamp(c, 0.0, 1.0), x2 = x * x, m = x2 * x2 * x;  // Schlick
    f += metallic_ * (f0_ + (Vec3d::Ones() - f0_) * m);
  }
  return f;
}

double PrincipledBsdf::ggxD(const Vec3d& h) const {
  if (h.z() <= 0) return 0;
  const double a2 = alpha_ * alpha_, c2 = h.z() * h.z();
  const double d = c2 * (a2 - 1) + 1;
  return a2 / (kPi * d * d);
}

static double lambda(const Vec3d& v, double alpha) {
  const double c2 = v.z() * v.z();
  if (c2 <= 0) return 1e30;
  const double t2 = (1 - c2) / c2;
  return 0.5 * (-1 + std::sqrt(1 + alpha * alpha * t2));
}

double PrincipledBsdf::smithG1(const Vec3d& v) const { return 1.0 / (1.0 + (cached_ && v == cache_.wo ? cache_.lambda : lambda(v, alpha_))); }

// Proportional to the lobes' albedo estimates, clamped so that neither starves.
static double glossyChoice(double fs, double fd) { return fd <= 0 ? 1.0 : fs <= 0 ? 0.0 : std::clamp(fs / (fs + fd), 0.1, 0.9); }

const PrincipledBsdf::OutgoingTerms& PrincipledBsdf::outgoing(const Vec3d& wo) const {
  if (!cached_ || cache_.wo != wo) {
    cache_.wo = wo;
    cache_.fresnelLum = luminance(fresnel(wo.z()));
    cache_.lambda = lambda(wo, alpha_);
    cache_.diffuseLum = luminance(diffuse_) * (1 - cache_.fresnelLum);
    cache_.glossyProb = glossyChoice(cache_.fresnelLum, cache_.diffuseLum);
    cached_ = true;
  }
  return cache_;
}

double PrincipledBsdf::specularProbability(const Vec3d& wo, LobeChoice choice) const {
  const OutgoingTerms& t = outgoing(wo);
  return choice.isDefault() ? t.glossyProb : glossyChoice(choice.glossy * t.fresnelLum, choice.diffuse * t.diffuseLum);
}

Vec3d PrincipledBsdf::sampleVisibleNormal(const Vec3d& wo, const Vec2d& u) const {
  // Stretch, sample the projected hemisphere, unstretch (Heitz 2018, "Sampling the GGX
  // distribution of visible normals").
  const Vec3d vh = unit(Vec3d(alpha_ * wo.x(), alpha_ * wo.y(), wo.z()));
  const double lensq = vh.x() * vh.x() + vh.y() * vh.y();
  const Vec3d t1 = lensq > 0 ? Vec3d(-vh.y(), vh.x(), 0) / std::sqrt(lensq) : Vec3d(1, 0, 0);
  const Vec3d t2 = vh.cross(t1);
  const double r = std::sqrt(u.x());
  const SinCos phi = sinCos(2 * kPi * u.y());
  const double p1 = r * phi.cos;
  double p2 = r * phi.sin;
  const double s = 0.5 * (1 + vh.z());
  p2 = (1 - s) * std::sqrt(std::max(0.0, 1 - p1 * p1)) + s * p2;
  const Vec3d nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0, 1 - p1 * p1 - p2 * p2)) * vh;
  return unit(Vec3d(alpha_ * nh.x(), alpha_ * nh.y(), std::max(1e-9, nh.z())));
}

double PrincipledBsdf::visibleNormalPdf(const Vec3d& wo, const Vec3d& h) const {
  if (wo.z() <= 0) return 0;
  return smithG1(wo) * std::max(0.0, wo.dot(h)) * ggxD(h) / wo.z();
}

// Probability of picking the glossy lobe among the allowed ones.
static double glossyPick(double ps, PrincipledBsdf::Lobes lobes) {
  if (!lobes.glossy) return 0;
  if (!lobes.diffuse) return 1;
  return ps;
}

double PrincipledBsdf::pdf(const Vec3d& wo, const Vec3d& wi, Lobes lobes, LobeChoice choice) const {
  if (wo.z() <= 0 || wi.z() <= 0 || !lobes.any()) return 0;
  const double pg = glossyPick(specularProbability(wo, choice), lobes);
  double p = 0;
  if (pg > 0) {
    const Vec3d h = unit(wo + wi);
    p += pg * visibleNormalPdf(wo, h) / (4 * wo.dot(h));
  }
  if (pg < 1) p += (1 - pg) * wi.z() / kPi;
  return p;
}

BsdfEval PrincipledBsdf::evalWithPdf(const Vec3d& wo, const Vec3d& wi, Lobes lobes, Lobes pdfLobes, LobeChoice choice) const {
  BsdfEval e;
  if (wo.z() <= 0 || wi.z() <= 0) return e;
  const double pg = pdfLobes.any() ? glossyPick(specularProbability(wo, choice), pdfLobes) : 0.0;
  Vec3d h = Vec3d::Zero();
  double D = 0;
  if (lobes.glossy || pg > 0) h = unit(wo + wi), D = ggxD(h);
  if (lobes.glossy) {
    const double G = 1.0 / (1.0 + outgoing(wo).lambda + lambda(wi, alpha_));  // height-correlated
    e.f.glossy = fresnel(wi.dot(h)) * (D * G / (4 * wo.z() * wi.z()));
  }
  if (lobes.diffuse) {
    // The diffuse base receives what the specular layer does not reflect on the way in and out
    // (a cheap, reciprocal energy split).
    const double kd = (1 - luminance(fresnel(wi.z()))) * (1 - outgoing(wo).fresnelLum);
    e.f.diffuse = diffuse_ * (kd / kPi);
  }
  if (!pdfLobes.any()) return e;
  // As pdf() computes it (visibleNormalPdf with this h and D).
  if (pg > 0) e.pdf += pg * (smithG1(wo) * std::max(0.0, wo.dot(h)) * D / wo.z()) / (4 * wo.dot(h));
  if (pg < 1) e.pdf += (1 - pg) * wi.z() / kPi;
  return e;
}

BsdfSample PrincipledBsdf::sample(const Vec3d& wo, const Vec2d& u, Lobes lobes, LobeChoice choice, Lobes alsoEval) const {
  BsdfSample s;
  if (wo.z() <= 0 || !lobes.any()) return s;
  const double pg = glossyPick(specularProbability(wo, choice), lobes);
  if (u.x() < pg) {
    const Vec3d h = sampleVisibleNormal(wo, Vec2d(remapWithin(u.x(), 0, pg), u.y()));
    s.wi = 2 * wo.dot(h) * h - wo;
    s.lobe = Lobe::Glossy;
  } else {
    s.wi = sampleCosineHemisphere(Vec2d(remapWithin(u.x(), pg, 1 - pg), u.y()));
    s.lobe = Lobe::Diffuse;
  }
  if (s.wi.z() <= 0) return BsdfSample{};
  const BsdfEval e = evalWithPdf(wo, s.wi, Lobes{lobes.diffuse || alsoEval.diffuse, lobes.glossy || alsoEval.glossy}, lobes, choice);
  s.pdf = e.pdf;
  s.f = e.f.of(lobes);
  s.lobes = e.f;
  if (!(s.pdf > 0)) return BsdfSample{};
  return s;
}

}  // namespace binsynth
