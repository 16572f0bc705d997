#pragma once
// A scene YAML file -> Scene (camera, objects with their meshes loaded once each, materials,
// lights). The format is documented in docs/scene-format.md.
#include <filesystem>

#include "config/material_library.h"
#include "config/rig_config.h"
#include "render/path_tracer.h"
#include "scene/scene.h"
#include "sensor/sensor_model.h"

namespace binsynth {

struct SceneFileOptions {
  std::vector<std::filesystem::path> materialDirs;  // searched after the scene's own materials:
};

// `render` (optional) receives the file's `render:` settings for the path tracer, `sensor` its
// `sensor:` model (the ideal one when the file has none), `rig` the sensors of `camera.rig`
// (docs/rigs.md; empty without a rig). With a rig, camera.pose is the rig's and scene.camera is
// its first sensor's camera.
struct SceneRig {
  Rigid3d worldFromRig = Rigid3d::Identity();  // camera.pose
  std::vector<SensorSpec> sensors;
  PinholeCamera camera(size_t s) const { return {sensors.at(s).intrinsics, worldFromRig * sensors.at(s).rigFromSensor}; }
};
Scene loadSceneFile(const std::filesystem::path& file, const SceneFileOptions& options, PathTracerSettings* render = nullptr,
                    SensorModel* sensor = nullptr, SceneRig* rig = nullptr);

// Loads the objects of an `objects:` list into `scene` (shared by the scene, drop and
// codebook configs). Meshes are cached by (path, units, repair) so copies are instanced.
class ObjectLoader {
 public:
  ObjectLoader(Scene& scene, const MaterialLibrary& library);
  void defineMaterials(const YamlNode& materials);  // an inline `materials:` map
  int materialIndex(const std::string& name, const YamlNode& where);
  // Returns the model index for a mesh/primitive description (`mesh`+`units`+`repair` or `primitive`).
  int loadModel(const YamlNode& objectNode);
  void addObject(const YamlNode& objectNode);

 private:
  Scene& scene_;
  const MaterialLibrary& library_;
  std::map<std::string, int> materialByName_;
  std::map<std::string, int> modelByKey_;
};

}  // namespace binsynth
