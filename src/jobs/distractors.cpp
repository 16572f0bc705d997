#include "jobs/distractors.h"

#include "assets/primitives.h"
#include "jobs/scene_randomizer.h"

namespace binsynth {

std::vector<Distractor> drawDistractors(Rng& rng, const DistractorConfig& c, const std::vector<Material>& presets) {
  std::vector<Distractor> out;
  if (!c.any()) return out;
  const int n = static_cast<int>(rng.uniformInt(c.count.first, c.count.second));
  const int choices = static_cast<int>(c.shapes.size() + c.meshes.size());
  for (int i = 0; i < n; ++i) {
    Distractor d;
    const int pick = static_cast<int>(rng.uniformInt(0, choices - 1));
    if (pick < static_cast<int>(c.shapes.size())) {
      const std::string& shape = c.shapes[pick];
      const double size = rng.uniform(c.sizeMm.first, c.sizeMm.second);
      Model m;
      m.source = "distractor:" + shape;
      if (shape == "box") {
        m.parts.push_back({makeBox(Vec3d(size, size * rng.uniform(0.3, 1.0), size * rng.uniform(0.15, 1.0))), -1});
      } else if (shape == "cylinder") {
        const double height = size * rng.uniform(0.2, 1.0), radius = 0.5 * size * rng.uniform(0.3, 1.0);
        m.parts.push_back({makeCylinder(radius, height), -1});
      } else {
        m.parts.push_back({makeSphere(0.5 * size, 12, 24), -1});
      }
      d.model = std::make_shared<const Model>(std::move(m));
    } else {
      d.model = c.meshes[pick - c.shapes.size()];
    }
    // A convex hull is plenty for clutter (no decomposition, no cache entry per random shape).
    d.physics.surface = makePartSurface(*d.model);
    d.physics.geometry = buildCollisionGeometry(*d.model, *d.physics.surface, CollisionMethod::Hull, DecompositionParams{}, {});
    d.physics.density = rng.uniform(0.3, 2.5);
    d.material = jitterMaterial(rng, presets.at(static_cast<size_t>(rng.uniformInt(0, static_cast<int64_t>(presets.size()) - 1))), 0.08, 0.15);
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace binsynth
