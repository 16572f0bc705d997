#pragma once
// Re-measures a binsynth scene's interpenetration from what the dataset holds: the annotated
// instances' poses in scene_gt (first view), the models, and the bin recorded in
// scene_physics.json. Independent of the drop: it sees only the files.
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "physics/part_surface.h"

namespace binsynth {

struct PileCheck {
  bool recorded = false;     // the scene has a scene_physics.json
  double partPart = 0, partBin = 0;                  // re-measured, mm
  double recordedPartPart = 0, recordedPartBin = 0;  // as recorded
  std::vector<std::string> problems;
};

// surfaceOf(obj_id) gives the model's surface, or null when it cannot be loaded.
PileCheck checkPile(const std::filesystem::path& sceneDir, const nlohmann::json& sceneCamera, const nlohmann::json& sceneGt,
                    const std::function<std::shared_ptr<const PartSurface>(int)>& surfaceOf);

}  // namespace binsynth
