#pragma once
// YAML -> dataset job (docs/dataset.md lists every key with its default).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "assets/symmetry.h"
#include "config/physics_config.h"
#include "dataset/visibility.h"
#include "render/path_tracer.h"
#include "scene/camera.h"

namespace binsynth {

// Objects that are not the part, dropped into the bin with it (not annotated). Each scene draws
// a count, then per object a primitive (random proportions, largest side in sizeMm) or one of
// the user meshes, and a material preset (jittered).
struct DistractorConfig {
  std::pair<int, int> count{0, 0};
  std::vector<std::string> shapes{"box", "cylinder", "sphere"};
  std::pair<double, double> sizeMm{10, 40};
  std::vector<std::shared_ptr<const Model>> meshes;
  std::vector<std::string> materials{"cardboard", "brushed_steel", "grey_bin", "black_bin", "matte_floor"};
  bool any() const { return count.second > 0; }
};

// One type of annotated part: its mesh and physics, its COCO category name, its symmetries (for
// models_info.json), and how many go into a scene: a [min, max] of its own, or a share, by
// weight, of the scene's `count`.
struct PartType {
  PartConfig part;
  std::string name;  // COCO category name; default: the obj_id
  SymmetrySpec symmetry;
  double weight = 1;
  std::optional<std::pair<int, int>> count;
};

struct DatasetConfig {
  uint64_t seed = 1;
  int scenes = 1, views = 5;
  std::string name = "binsynth";
  int firstScene = 0;                 // scene folder ids start here (several jobs, one dataset)
  nlohmann::json configJson;          // the file as written (YamlNode::toJson), for the job's record
  std::vector<PartType> parts;        // `part:` (one type) or `parts:` (a list)
  std::pair<int, int> count{30, 30};  // parts per scene shared by the types without a count of their own
  int sampleTypes = 0;                // > 0: each scene uses this many of the types, drawn per scene
  bool anySharedCount() const {
    for (const PartType& t : parts)
      if (!t.count) return true;
    return false;
  }
  BinSpec bin;
  std::string binMaterial = "blue_bin", floorMaterial = "matte_floor";
  // Bin appearance, one draw per scene: a preset from the list (empty = binMaterial), then its
  // hue rotated by up to +-binHueJitterDeg and its brightness scaled by 1 +- binValueJitter.
  std::vector<std::string> binMaterials;
  double binHueJitterDeg = 0, binValueJitter = 0;
  // Floor texture per scene: none (the plain floor material), procedural, or an image drawn
  // from a folder (floorTextureFiles, sorted); one texture tile spans floorTileMm.
  enum class FloorTextures { None, Procedural, Folder } floorTextures = FloorTextures::None;
  std::vector<std::string> floorTextureFiles;
  std::pair<double, double> floorTileMm{200, 600};
  DropSpec drop;
  DecompositionParams decomposition;
  DistractorConfig distractors;
  // Camera.
  PinholeIntrinsics intrinsics{640, 480, 615.0, 615.0, 319.5, 239.5};
  double capAngleDeg = 20, heightMin = 270, heightMax = 330, lookJitter = 15, rollMaxDeg = 180;
  // Lights.
  std::pair<int, int> lightCount{1, 4};
  double lightIntensityMin = 3, lightIntensityMax = 12, temperatureMin = 3500, temperatureMax = 6500;
  double lightHeightMin = 500, lightHeightMax = 1200, lightSpread = 400, lightSize = 200;
  double envMin = 0.1, envMax = 0.4;
  // Material jitter around the part preset.
  double albedoJitter = 0.05, roughnessJitter = 0.1;
  PathTracerSettings render;
  std::string rgbFormat = "jpg";
  int jpegQuality = 95;
  double depthScale = 0.1;
  VisibilityRule visibility;  // mask_visib rule: exact (default) or bop19
};

// Material preset names are looked up in `materialDirs` now, so that an unknown one is reported
// at its place in the file.
DatasetConfig parseDatasetConfig(const std::string& file, const std::vector<std::filesystem::path>& materialDirs);

// Known sensors, for `camera: {preset: NAME}`.
bool intrinsicsPreset(const std::string& name, PinholeIntrinsics& k);

}  // namespace binsynth
