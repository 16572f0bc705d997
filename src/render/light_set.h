#pragma once
// The scene's lights for next-event estimation and for MIS with BSDF sampling. Rect and sphere
// lights are emitters that BSDF-sampled rays can hit (intersected analytically: a handful of
// lights, no Embree geometry); point and spot lights are delta lights (NEE only).
// Positions in mm; inverse-square falloff of point and spot lights in metres.
#include <memory>
#include <vector>

#include "render/env_map.h"
#include "render/spherical_rect.h"
#include "scene/light.h"

namespace binsynth {

struct LightSample {
  Vec3d wi = Vec3d::Zero();  // unit direction towards the light
  double dist = 0;           // mm to the emitting point (infinity for the environment)
  Vec3d Li = Vec3d::Zero();  // incident radiance (area, env) or intensity / r^2 (delta lights)
  double pdf = 0;            // solid angle density including the light choice; 1/N for delta lights
  bool delta = false;
  int light = -1;            // index of the sampled light
};

struct LightHit {
  double t = 0;              // along the (unit) ray, mm
  Vec3d Le = Vec3d::Zero();
  int light = -1;
};

// Next-event estimation picks a light with probability proportional to an estimate of what it
// contributes (90 %) mixed with uniform (10 %, so that no light starves when the estimate
// misleads): the irradiance it gives an upward-facing (world +z) surface at sceneCenter, the
// bin floor's centre in pile scenes, where the camera looks down on the parts' tops. A small
// bright sun in a sky map counts with its real irradiance, not with the map's mean.
//
// Sampling: rect lights uniformly in the solid angle they subtend (spherical rectangles),
// sphere lights in their cone, environment maps by luminance x sin(theta). A constant sky is
// handled as Cycles handles it ("background MIS disabled"): it gets no light samples, which go
// to the lamps; the BSDF-sampled continuation rays (cosine-distributed for the diffuse lobe)
// see it. The path tracer also casts such a ray from a path's last vertex (render/path_tracer.h).
enum class LightSelection { Power, Uniform };

class LightSet {
 public:
  // Loads environment maps.
  explicit LightSet(const std::vector<Light>& lights, const Vec3d& sceneCenter = Vec3d::Zero(),
                    LightSelection selection = LightSelection::Power);

  bool empty() const { return lights_.empty(); }
  size_t size() const { return lights_.size(); }
  // u.x picks the light and, rescaled within the choice (remapWithin), u places the sample on it.
  LightSample sample(const Vec3d& x, const Vec2d& uPickAndPlace) const;
  // Nearest emitter (rect, sphere) hit by the unit ray (o, d) before tmax, not counting light
  // `skip` (a ray towards a sample of a light cannot meet that light before the sample: a rect
  // is flat, and a sphere's sample is the first point the ray meets).
  bool intersect(const Vec3d& o, const Vec3d& d, double tmax, LightHit& hit, int skip = -1) const;
  // Density (solid angle, with the light choice) with which sample() would pick direction d
  // towards light `index` from x, given the hit distance t.
  double pdf(int index, const Vec3d& x, const Vec3d& d, double t) const;
  // Environment radiance and its light-sampling density for escaping rays: 0 for a constant sky
  // (not light-sampled).
  Vec3d environment(const Vec3d& d) const;
  double environmentPdf(const Vec3d& d) const;
  bool hasEnvironment() const { return envIndex_ >= 0; }
  bool hasConstantSky() const { return envIndex_ >= 0 && !envMap_; }

 private:
  std::vector<Light> lights_;
  std::vector<Vec3d> emission_;  // colour x intensity
  std::vector<RectFrame> rects_;  // per light; the rect lights' corner and edges
  std::vector<double> pick_, pickCdf_;  // light choice probabilities (0 for a constant sky) and their running sum
  int envIndex_ = -1;
  std::unique_ptr<EnvironmentMap> envMap_;
};

}  // namespace binsynth
