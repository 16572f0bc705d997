#pragma once
// Distractor objects for one scene: drawn from the DistractorConfig with the scene's own Rng,
// each with its render model, its collision body (convex hull) and its material.
#include <memory>
#include <vector>

#include "config/dataset_config.h"
#include "core/rng.h"
#include "physics/bin_drop.h"

namespace binsynth {

struct Distractor {
  std::shared_ptr<const Model> model;
  PartPhysics physics;
  Material material;
};

// presets: the materials named by config.materials, in that order.
std::vector<Distractor> drawDistractors(Rng& rng, const DistractorConfig& config, const std::vector<Material>& presets);

}  // namespace binsynth
