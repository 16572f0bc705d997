#pragma once
// The principled subset: a Lambert base (base colour x (1 - metallic)) under a GGX microfacet
// specular lobe (Smith height-correlated masking-shadowing, visible-normal sampling). Dielectric
// specular uses the exact dielectric Fresnel of the IOR (scaled by `specular`); metals use
// Schlick's Fresnel towards the base colour. All vectors in the local shading frame (z = n).
#include "assets/material.h"
#include "core/math.h"

namespace binsynth {

enum class Lobe { None, Diffuse, Glossy };

// A lobe mask restricts the BSDF to some lobes (per-lobe bounce limits): eval, pdf and sample
// then describe the restricted BSDF, sampled only among the allowed lobes.
struct BsdfLobes {
  bool diffuse = true, glossy = true;
  bool any() const { return diffuse || glossy; }
};

// How much each allowed lobe counts when sampling picks a lobe: the glossy lobe is picked with
// probability weight x albedo estimate over the allowed lobes' sum, clamped to [0.1, 0.9].
struct LobeChoice {
  double diffuse = 1, glossy = 1;
  bool isDefault() const { return diffuse == 1 && glossy == 1; }
};

// The BSDF value split by lobe (a path's lobe limits weigh them differently in MIS).
struct BsdfValue {
  Vec3d diffuse = Vec3d::Zero(), glossy = Vec3d::Zero();
  Vec3d sum() const { return diffuse + glossy; }
  Vec3d of(BsdfLobes lobes) const {
    return (lobes.diffuse ? diffuse : Vec3d::Zero()) + (lobes.glossy ? glossy : Vec3d::Zero());
  }
};

struct BsdfSample {
  Vec3d wi = Vec3d::Zero();
  Vec3d f = Vec3d::Zero();  // BSDF value of the allowed lobes (not multiplied by the cosine)
  BsdfValue lobes;          // per lobe: the allowed ones (f is their sum) and the alsoEval ones
  double pdf = 0;           // solid angle, of the whole mixture (used for MIS)
  Lobe lobe = Lobe::None;
};

// The BSDF value and, for another lobe mask, the sampling density of the same direction: one
// half vector and one GGX term for both (next-event estimation needs both, as does sampling).
struct BsdfEval {
  BsdfValue f;
  double pdf = 0;
};

class PrincipledBsdf {
 public:
  PrincipledBsdf(const Vec3d& baseColor, double roughness, double metallic, double ior, double specular);

  using Lobes = BsdfLobes;
  Vec3d eval(const Vec3d& wo, const Vec3d& wi, Lobes lobes = {}) const { return evalLobes(wo, wi, lobes).sum(); }
  BsdfValue evalLobes(const Vec3d& wo, const Vec3d& wi, Lobes lobes = {}) const { return evalWithPdf(wo, wi, lobes, Lobes{false, false}).f; }
  BsdfEval evalWithPdf(const Vec3d& wo, const Vec3d& wi, Lobes lobes, Lobes pdfLobes, LobeChoice choice = {}) const;
  double pdf(const Vec3d& wo, const Vec3d& wi, Lobes lobes = {}, LobeChoice choice = {}) const;
  // u.x picks the lobe (with `choice`'s weights) and, rescaled within the pick (remapWithin), u
  // is the direction. BsdfSample::lobes holds each allowed lobe's value for that direction and,
  // from the same half vector, the value of the `alsoEval` lobes (not sampled).
  BsdfSample sample(const Vec3d& wo, const Vec2d& u, Lobes lobes = {}, LobeChoice choice = {}, Lobes alsoEval = {false, false}) const;

  const Vec3d& baseColor() const { return f0_; }
  // Lobes that reflect anything (a metal has no diffuse lobe, a specular-0 dielectric no glossy one).
  Lobes nonZeroLobes() const { return {diffuse_.maxCoeff() > 0, metallic_ > 0 || specular_ > 0}; }

  // Pieces, exposed for tests.
  double ggxD(const Vec3d& h) const;
  double smithG1(const Vec3d& v) const;
  double alpha() const { return alpha_; }
  Vec3d fresnel(double cosThetaI) const;
  double specularProbability(const Vec3d& wo, LobeChoice choice = {}) const;
  Vec3d sampleVisibleNormal(const Vec3d& wo, const Vec2d& u) const;  // Heitz 2018
  double visibleNormalPdf(const Vec3d& wo, const Vec3d& h) const;    // density of h, not of wi

 private:
  // Terms that depend only on wo, computed once per shading point (eval/pdf/sample are called
  // several times with the same wo).
  struct OutgoingTerms {
    Vec3d wo{0, 0, 0};
    double fresnelLum = 0, diffuseLum = 0, glossyProb = 0, lambda = 0;
  };
  const OutgoingTerms& outgoing(const Vec3d& wo) const;
  mutable OutgoingTerms cache_;
  mutable bool cached_ = false;
  Vec3d diffuse_;
  Vec3d f0_;
  double alpha_;
  double metallic_, ior_, invIor2_, specular_;
};

// Fresnel reflectance of a dielectric of relative IOR eta; invEta2 = 1 / eta^2 (a material
// computes it once, not at every call).
double dielectricFresnel(double cosThetaI, double eta, double invEta2);

}  // namespace binsynth
