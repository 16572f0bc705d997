#pragma once
// A settled pile as a renderable Scene: the bin, a floor under it, and the parts at their poses.
#include <vector>

#include "config/material_library.h"
#include "config/physics_config.h"
#include "scene/scene.h"

namespace binsynth {

struct PileSceneMaterials {
  Material part, bin, floor;
};

Scene buildPileScene(const PartConfig& part, const BinSpec& bin, const std::vector<Rigid3d>& worldFromModel,
                     const PileSceneMaterials& materials, const PinholeCamera& camera);

// The floor plane under the bin (mm, centred): large enough to fill every view.
Vec2d floorPlaneSize(const BinSpec& bin);

// Straight down from `height` mm above the bin floor, focal length fitting the inner bin.
PinholeCamera overheadCamera(const BinSpec& bin, int width, int height, double heightMm);

}  // namespace binsynth
