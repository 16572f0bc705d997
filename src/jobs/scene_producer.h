#pragma once
// The dataset job's producer, with no files: scene(k) settles pile k and dresses it (bin and
// floor looks, jittered materials, distractors, lights, every view's camera or rig pose), and
// frame(s, v, sensor) renders view v of it as one sensor of the rig sees it, in memory (ground
// truth, RGB or grey, depth, sensor model, labels). All sensors share the pile, the BVHs and the
// lights. `binsynth generate` writes
// its frames with BopSceneWriter; the Python API hands them to numpy. Every draw comes from
// deriveSeed(job seed, k, purpose) (views: k * 1000 + v), so any scene or view can be made alone,
// in any order or thread, with the same bytes.
#include <filesystem>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <vector>

#include "config/dataset_config.h"
#include "dataset/sensor_frame.h"
#include "jobs/distractors.h"
#include "jobs/part_physics.h"
#include "jobs/pick_labels.h"
#include "jobs/pile_scene.h"
#include "physics/bin_drop.h"
#include "render/embree_scene.h"
#include "render/light_set.h"
#include "render/texture.h"
#include "scene/scene.h"

namespace binsynth {

struct ProducerOptions {
  std::vector<std::filesystem::path> materialDirs;  // where preset names are looked up
  std::filesystem::path cacheDir;                    // convex decomposition cache
};

// What every scene shares: materials and each part type's collision pieces, all checked before
// anything is written.
struct JobAssets {
  std::vector<Material> typeMats;
  std::vector<PartPhysics> typePhys;
  Material floorMat;
  std::vector<Material> binPresets, distractorPresets;
  double collisionSeconds = 0;  // building (or loading and checking) the collision pieces
};

// What a drop kind is: part type `index`, or distractor `index` of the scene.
struct BodyKind {
  enum class Role { Part, Distractor } role;
  int index;
};

// The settled bodies of a scene, each with its kind (drop.kind indexes `kinds`).
struct Pile {
  DropResult drop;
  std::vector<BodyKind> kinds;
  std::vector<Distractor> distractors;
  std::vector<PlacedPart> parts;
  std::vector<int> asked, placed;  // per part type
  int partsAsked = 0;
};

// A settled, dressed scene with its BVHs; views are rendered from it by SceneProducer::frame.
// Not copyable or movable (the BVHs refer to `scene`); frames of one scene render one at a time.
struct ProducedScene {
  int id = 0;                         // scene id (first_scene + index)
  Pile pile;
  Scene scene;                        // scene.camera is the last rendered frame's
  std::vector<Rigid3d> worldFromRig;  // every view's camera (with a rig: the rig frame), drawn in order from one stream
  nlohmann::json physicsRecord;       // scene_physics.json
  double physicsSeconds = 0, bvhSeconds = 0, pickSeconds = 0;
  PickScene pickScene;                // the render surfaces per instance (pick labels on)
  std::vector<PartPick> pick;         // the support graph and grasps per instance (pick labels on)
  EmbreeDevice device;
  std::unique_ptr<const EmbreeScene> watertight, fast;  // ground truth; shading
  std::unique_ptr<const LightSet> lights;
  std::unique_ptr<const TextureCache> textures;
  std::mutex rendering;

  ProducedScene() = default;
  ProducedScene(const ProducedScene&) = delete;
  ProducedScene& operator=(const ProducedScene&) = delete;
};

class SceneProducer {
 public:
  // Resolves presets and builds each part type's collision pieces; throws InputError (with the
  // config's file:line:col) when the parts cannot fit the bin.
  SceneProducer(DatasetConfig cfg, const ProducerOptions& options);
  const DatasetConfig& config() const { return cfg_; }
  const JobAssets& assets() const { return assets_; }
  int views() const { return cfg_.views; }
  int sensors() const { return static_cast<int>(cfg_.rig.size()); }

  // Scene id k (first_scene + index): its pile, look, lights and cameras.
  std::unique_ptr<ProducedScene> scene(int k) const;
  // Sensor `sensor` of the rig in view v of a produced scene: exactly what `generate` writes for
  // it. Frames of one scene render one at a time (the scene's mutex).
  SensorFrame frame(ProducedScene& s, int v, int sensor = 0) const;
  // That sensor's camera in view v: its intrinsics at worldFromRig(v) * rigFromSensor.
  PinholeCamera camera(const ProducedScene& s, int v, int sensor = 0) const;

 private:
  DatasetConfig cfg_;
  JobAssets assets_;
};

}  // namespace binsynth
