#pragma once
// YAML -> dataset job (docs/dataset.md lists every key with its default).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "assets/appearance.h"
#include "assets/symmetry.h"
#include "assets/texture_sets.h"
#include "config/yaml_node.h"
#include "config/physics_config.h"
#include "config/pick_config.h"
#include "config/rig_config.h"
#include "dataset/visibility.h"
#include "render/path_tracer.h"
#include "scene/camera.h"
#include "sensor/sensor_model.h"

namespace binsynth {

// PBR texture sets for some objects (bin_appearance, distractors, materials.textures for parts):
// a set per scene (per object), box-projected, one repeat per tile drawn from tileMm, turned by
// a uniform angle.
struct TextureSetDraw {
  std::vector<TextureSet> sets;
  std::pair<double, double> tileMm{50, 200};
  double share = 1;  // parts: the chance that a part type wears a set in a scene
  bool any() const { return !sets.empty(); }
};

// Objects that are not the part, dropped into the bin with it (not annotated). Each scene draws
// a count, then per object a primitive (random proportions, largest side in sizeMm) or one of
// the user meshes, and a material preset (jittered).
struct DistractorConfig {
  std::pair<int, int> count{0, 0};
  std::vector<std::string> shapes{"box", "cylinder", "sphere"};
  std::pair<double, double> sizeMm{10, 40};
  std::vector<std::shared_ptr<const Model>> meshes;
  std::vector<std::string> materials{"cardboard", "brushed_steel", "grey_bin", "black_bin", "matte_floor"};
  TextureSetDraw textures;  // textures: DIR, tile_mm
  bool any() const { return count.second > 0; }
};

// One type of annotated part: its mesh and physics, its COCO category name, its symmetries (for
// models_info.json), and how many go into a scene: a [min, max] of its own, or a share, by
// weight, of the scene's `count`.
struct PartType {
  PartConfig part;
  FileAppearance appearance = FileAppearance::Use;  // file_colors: use (the file's colours and textures) | ignore (the preset only)
  std::string name;  // COCO category name; default: the obj_id
  SymmetrySpec symmetry;
  double weight = 1;
  std::optional<std::pair<int, int>> count;
};

// camera: where each view's camera is drawn (a cap above the bin centre).
// With a rig (camera.rig) the drawn pose is the rig's, and each sensor sits at its rigFromSensor.
struct CameraSampling {
  PinholeIntrinsics intrinsics{640, 480, 615.0, 615.0, 319.5, 239.5, {}};  // with a rig: its first sensor's
  double capAngleDeg = 20, heightMin = 270, heightMax = 330, lookJitter = 15, rollMaxDeg = 180;
  double azimuthMin = 0, azimuthMax = 2 * 3.14159265358979323846;  // radians, of the camera position about the bin centre
};

// lights: rect lights above the bin and a constant environment, drawn per scene.
struct LightSampling {
  std::pair<int, int> count{1, 4};
  double intensityMin = 3, intensityMax = 12, temperatureMin = 3500, temperatureMax = 6500;
  double heightMin = 500, heightMax = 1200, spread = 400, size = 200;
  double envMin = 0.1, envMax = 0.4;
  // environment_maps: DIR of equirectangular HDR/EXR maps, one drawn per scene, turned about the
  // vertical by a uniform angle, its intensity drawn from [envMin, envMax] (empty: a constant sky).
  std::vector<std::string> environmentMaps;
};

// bin.material and bin_appearance: one draw per scene, a preset from `materials` (empty = the
// bin's material), its hue rotated by up to +-hueJitterDeg and its brightness scaled by
// 1 +- valueJitter.
struct BinAppearance {
  std::string material = "blue_bin";
  std::vector<std::string> materials;
  double hueJitterDeg = 0, valueJitter = 0;
  std::vector<TextureSet> textures;  // textures: DIR of PBR sets, one drawn per scene (empty: none)
  std::pair<double, double> tileMm{100, 400};  // one repeat of the set spans this many mm (drawn per scene)
};

// floor: its material, and a texture per scene: none, procedural, or an image drawn from a
// folder (textureFiles, sorted); one texture tile spans tileMm.
struct FloorConfig {
  std::string material = "matte_floor";
  enum class Textures { None, Procedural, Folder, Sets } textures = Textures::None;
  std::vector<std::string> textureFiles;
  std::vector<TextureSet> sets;  // Sets: a folder of PBR texture sets
  std::pair<double, double> tileMm{200, 600};
};

// output: image formats and the visible-mask rule.
struct OutputConfig {
  std::string rgbFormat = "jpg";
  int jpegQuality = 95;
  double depthScale = 0.1;
  VisibilityRule visibility;  // mask_visib rule: exact (default) or bop19
  // depth/ holds the sensor model's depth ("sensor", the default; with the ideal sensor that is
  // the exact depth), the exact depth ("clean"), or the sensor's with the exact one in depth_gt/ ("both").
  std::string depth = "sensor";
};

struct DatasetConfig {
  uint64_t seed = 1;
  int scenes = 1, views = 5;
  std::string name = "binsynth";
  int firstScene = 0;                 // scene folder ids start here (several jobs, one dataset)
  nlohmann::json configJson;          // the file as written (YamlNode::toJson), for the job's record
  std::vector<PartType> parts;        // `part:` (one type), `parts:` (a list) or `parts_from:`
  std::pair<int, int> count{30, 30};  // parts per scene shared by the types without a count of their own
  int sampleTypes = 0;                // > 0: each scene uses this many of the types, drawn per scene
  // "file:line:col: field" of `count` and `bin`, for the checks that need the parts' collision
  // geometry first (they run after parsing, still before anything is written).
  std::string countWhere, binWhere;
  bool anySharedCount() const {
    for (const PartType& t : parts)
      if (!t.count) return true;
    return false;
  }
  BinSpec bin;
  BinAppearance binLook;
  FloorConfig floor;
  DropSpec drop;
  DecompositionParams decomposition;
  DistractorConfig distractors;
  CameraSampling camera;
  LightSampling lights;
  // Material jitter around each part type's preset.
  double albedoJitter = 0.05, roughnessJitter = 0.1;
  TextureSetDraw partTextures;  // materials.textures: PBR sets worn by the parts (by option)
  PathTracerSettings render;
  OutputConfig output;
  SensorModel sensor;                 // docs/sensors.md; "ideal" = exact images
  // The sensors each view is imaged by: camera.rig's, or one named "" made from camera, sensor and
  // output (the classic single-sensor layout). Two or more: BOP's multi-sensor layout (docs/rigs.md).
  std::vector<SensorSpec> rig;
  bool multiSensor() const { return rig.size() > 1; }
  PickConfig pick;  // pick labels, scene_pick.json (docs/pick.md); off by default
};

// Material preset names are looked up in `materialDirs` now, so that an unknown one is reported
// at its place in the file.
DatasetConfig parseDatasetConfig(const std::string& file, const std::vector<std::filesystem::path>& materialDirs);
DatasetConfig parseDatasetConfig(const YamlNode& root, const std::vector<std::filesystem::path>& materialDirs);

}  // namespace binsynth
