#pragma once
// A settled pile as a renderable Scene: the bin, a floor under it, and the parts at their poses.
#include <vector>

#include "config/material_library.h"
#include "config/physics_config.h"
#include "scene/scene.h"

namespace binsynth {

// A part type as the scene shows it, and one settled part.
struct PileModel {
  std::shared_ptr<const Model> model;
  int objId = 0;
  Material material;                   // every part of the model, unless:
  std::vector<Material> partMaterials;  // one per model part (assets/appearance.h), or empty
};
struct PlacedPart {
  int type = 0;  // index into the PileModel list
  Rigid3d worldFromModel = Rigid3d::Identity();
};

// Models: the bin, the floor plane, then one per type; materials: one per type (or one per part
// of a type with partMaterials), then bin and floor; instances: bin, floor, then the parts in the given order (annotated, with their obj_id).
Scene buildPileScene(const std::vector<PileModel>& types, const std::vector<PlacedPart>& parts, const BinSpec& bin,
                     const Material& binMaterial, const Material& floorMaterial, const PinholeCamera& camera);

// One part type: every pose is a part of it.
Scene buildPileScene(const PileModel& type, const std::vector<Rigid3d>& worldFromModel, const BinSpec& bin, const Material& binMaterial,
                     const Material& floorMaterial, const PinholeCamera& camera);

// The floor plane under the bin (mm, centred): large enough to fill every view.
Vec2d floorPlaneSize(const BinSpec& bin);

// Straight down from `height` mm above the bin floor, focal length fitting the inner bin.
PinholeCamera overheadCamera(const BinSpec& bin, int width, int height, double heightMm);

}  // namespace binsynth
