// binsynth generate CONFIG.yaml --out DIR [--shard i/N] [--only-scene K]: the dataset job.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <filesystem>

#include "cli/commands.h"
#include "config/material_library.h"
#include "core/error.h"
#include "dataset/dataset_coco.h"
#include "jobs/generate_job.h"
#include "core/progress.h"
#include "core/threads.h"
#include "config/render_config.h"

namespace binsynth {
namespace fs = std::filesystem;

Command addGenerateCommand(CLI::App& app, const GlobalOptions& global) {
  struct Args {
    std::string config, out, shard, cache, progress = "auto";
    int onlyScene = -1, firstScene = -1;
    bool overwrite = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("generate", "Generate a BOP (train_pbr) + COCO dataset from a config");
  sub->add_option("config", args->config, "Dataset config YAML (see docs/dataset.md)")->required();
  sub->add_option("--out", args->out, "Dataset folder (re-running skips complete scenes)")->required()->check(nonEmptyPath());
  sub->add_option("--shard", args->shard, "i/N: make only scenes k with k % N == i (e.g. $SLURM_ARRAY_TASK_ID/N)");
  sub->add_option("--only-scene", args->onlyScene, "Make only scene K (its folder id)")->check(CLI::Range(0, 1000000000));
  sub->add_option("--first-scene", args->firstScene, "Number the scene folders from F (overrides first_scene; several jobs, one dataset)")
      ->check(CLI::Range(0, 999000000));
  sub->add_flag("--overwrite", args->overwrite, "Replace this job's scenes in DIR when its config changed (default: refuse)");
  sub->add_option("--cache", args->cache, "Collision piece cache folder (default $XDG_CACHE_HOME/binsynth or ~/.cache/binsynth)");
  sub->add_option("--progress", args->progress, "bar (redrawn on stderr), log (a line per scene) or auto (bar on a terminal)")
      ->check(CLI::IsMember({"auto", "bar", "log"}));
  auto run = [args, &global]() -> int {
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<fs::path> materialDirs = configMaterialDirs(args->config);
    DatasetConfig cfg = parseDatasetConfig(args->config, materialDirs);
    const double loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (global.seedGiven) cfg.seed = global.seed;
    if (args->firstScene >= 0) cfg.firstScene = args->firstScene;
    GenerateOptions opts;
    if (!args->shard.empty()) parseShard(args->shard, opts.shardIndex, opts.shardCount);
    if (args->onlyScene >= 0 && (args->onlyScene < cfg.firstScene || args->onlyScene >= cfg.firstScene + cfg.scenes))
      throw InputError(fmt::format("--only-scene {}: the config has scenes {}-{}", args->onlyScene, cfg.firstScene, cfg.firstScene + cfg.scenes - 1));
    if (args->onlyScene >= 0) opts.onlyScene = args->onlyScene;
    opts.overwrite = args->overwrite;
    opts.producer = {materialDirs, args->cache.empty() ? defaultCacheDir() : fs::path(args->cache)};
    opts.progressBar = args->progress == "bar" || (args->progress == "auto" && stderrIsTerminal());
    const std::string imaging = cfg.multiSensor() ? fmt::format("rig of {} sensors ({})", cfg.rig.size(), rigSummary(cfg.rig))
                                                  : fmt::format("{}x{}", cfg.camera.intrinsics.width, cfg.camera.intrinsics.height);
    spdlog::info("generate {} -> {}: {} scenes x {} views{}{}, {}, {}, sensor {}, {}; config and meshes loaded in {:.2f} s", args->config,
                 args->out, cfg.scenes, cfg.views, opts.shardCount > 1 ? fmt::format(", shard {}/{}", opts.shardIndex, opts.shardCount) : "",
                 opts.onlyScene ? fmt::format(", only scene {}", *opts.onlyScene) : "", imaging, renderSummary(cfg.render), cfg.sensor.name,
                 threadsText(), loadSeconds);
    const StageSeconds st = runGenerate(cfg, args->out, opts);
    const double total = st.physics + st.bvh + st.groundTruth + st.render + st.sensor + st.encodeWrite + st.pick;
    spdlog::info("generated {} scenes / {} images ({} complete scenes skipped) in {:.1f} s: physics {:.2f} s, bvh {:.2f} s, ground truth {:.2f} s, "
                 "render {:.2f} s, sensor {:.2f} s, encode+write {:.2f} s{}",
                 st.scenes, st.images, st.skipped, total, st.physics, st.bvh, st.groundTruth, st.render, st.sensor, st.encodeWrite,
                 cfg.pick.enabled ? fmt::format(", pick labels {:.2f} s", st.pick) : "");
    if (cfg.multiSensor() && !st.sensorSeconds.empty()) {
      std::string split;
      for (size_t i = 0; i < cfg.rig.size(); ++i) split += fmt::format("{}{} {:.2f} s", i ? ", " : "", cfg.rig[i].name, st.sensorSeconds[i]);
      spdlog::info("per sensor (ground truth, render, sensor model, labels and writing): {}; shared per scene: physics and bvh", split);
    }
    std::string removed;
    for (const auto& [reason, n] : st.removedBy) removed += fmt::format("{}{} {}", removed.empty() ? "" : ", ", n, reason);
    spdlog::info("piles: {} bodies asked for, {} placed, {} removed{}{}; deepest render-mesh overlap kept {:.3f} mm; collision pieces {:.2f} s; dataset root (models) {:.2f} s{}",
                 st.asked, st.placed, st.asked - st.placed, removed.empty() ? "" : ": ", removed, st.maxPenetration, st.collision, st.datasetRoot,
                 st.warnings ? fmt::format("; {} scene(s) with a pile warning (see above)", st.warnings) : "");
    if (st.cocoWritten) spdlog::info("all scenes complete: wrote {}/coco_annotations.json", args->out);
    else
      spdlog::info("{} scenes of the dataset not complete yet ({}): coco_annotations.json is written when the last one is (or by binsynth finalize {})",
                   st.incomplete.size(), sceneList(st.incomplete), args->out);
    return 0;
  };
  return {sub, run};
}

}  // namespace binsynth
