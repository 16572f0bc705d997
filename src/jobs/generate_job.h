#pragma once
// The dataset job: S scenes x V views in the BOP train_pbr layout with COCO annotations.
// Scene k's random draws come only from (job seed, k, purpose), so any scene can be made alone
// (--only-scene) or in any shard with identical bytes. Several processes may share one output
// folder: the dataset-root files are written once and compared by the others, each scene is
// claimed with a lock (train_pbr/.NNNNNN.lock) that its maker holds while making it, and the
// dataset-level COCO is written by whichever process sees every scene complete.
#include <filesystem>
#include <functional>
#include <memory>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "config/dataset_config.h"
#include "jobs/scene_producer.h"
#include "scene/scene.h"

namespace binsynth {

struct GenerateOptions {
  int shardIndex = 0, shardCount = 1;
  std::optional<int> onlyScene;  // a scene id (first_scene + k)
  bool overwrite = false;         // replace this job's scenes when its config changed
  ProducerOptions producer;        // material folders, convex decomposition cache
  bool progressBar = false;        // redraw a bar on stderr (a terminal) instead of log lines
};

struct StageSeconds {
  double collision = 0;  // building (or loading and checking) the collision pieces, once per job
  double datasetRoot = 0;  // camera.json, models/ (PLY and models_info with the diameter), once per job
  double physics = 0, bvh = 0, groundTruth = 0, render = 0, sensor = 0, encodeWrite = 0;
  double pick = 0;  // pick labels (support graph and grasps per scene, suction per view)
  std::vector<double> sensorSeconds;  // per sensor of the rig: its ground truth, render, sensor model and writing
  int scenes = 0, images = 0, skipped = 0;
  int claimedElsewhere = 0;       // scenes another live process was making (its lock held)
  bool cocoWritten = false;       // every scene complete: coco_annotations.json written
  std::vector<int> incomplete;    // else the scenes still missing when this run ended
  // The piles of the scenes made: bodies asked for (parts and distractors), placed, removed by
  // reason, and the deepest render-mesh overlap kept (mm).
  int asked = 0, placed = 0;
  std::map<std::string, int> removedBy;
  double maxPenetration = 0;
  int warnings = 0;  // scenes with a pile warning (above the rim, fewer placed)
};

StageSeconds runGenerate(const DatasetConfig& cfg, const std::filesystem::path& outDir, const GenerateOptions& opts);
// The same with a producer already made (its config and assets; opts.producer unused).
StageSeconds runGenerate(const SceneProducer& producer, const std::filesystem::path& outDir, const GenerateOptions& opts);

// Writes one produced scene into a dataset folder exactly as `generate --only-scene` writes it
// (root files, the scene, the dataset COCO once every scene is complete), taking view v from
// frameOf(v, sensor) (frames already rendered, or rendered on demand). Skips a scene already complete.
using FrameSource = std::function<std::shared_ptr<const SensorFrame>(int view, int sensor)>;
StageSeconds writeProducedScene(const SceneProducer& producer, ProducedScene& scene, const std::filesystem::path& outDir,
                                const FrameSource& frameOf, bool overwrite = false);

// Scene id k (first_scene + its index) seen by view v, exactly as runGenerate renders it (pile,
// materials, lights, camera), without writing anything: for benchmarks on a dataset's own views.
Scene datasetViewScene(const DatasetConfig& cfg, int k, int v, const GenerateOptions& opts);

// Scene k belongs to shard i of N when k % N == i.
bool sceneInShard(int scene, int shardIndex, int shardCount);

}  // namespace binsynth
