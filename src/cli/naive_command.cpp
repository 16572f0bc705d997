// binsynth naive CONFIG.yaml --out DIR [--shard i/N] [--overwrite]: the "naive" detector set.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>

#include "cli/commands.h"
#include "core/threads.h"
#include "config/material_library.h"
#include "config/naive_config.h"
#include "core/error.h"
#include "core/progress.h"
#include "dataset/dataset_coco.h"
#include "jobs/naive_job.h"

namespace binsynth {
namespace fs = std::filesystem;

namespace {
struct Args {
  std::string config, out, shard, progress = "auto";
  bool overwrite = false;
};
}  // namespace

Command addNaiveCommand(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("naive", "The \"naive\" detector set: instances on random backgrounds, augmented (COCO + BOP masks)");
  sub->add_option("config", args->config, "Naive set config YAML (see docs/naive.md)")->required();
  sub->add_option("--out", args->out, "Output folder (a BOP dataset with the split train_naive/ and coco_annotations.json)")->required()->check(nonEmptyPath());
  sub->add_option("--shard", args->shard, "i/N: make only chunks k with k % N == i (e.g. $SLURM_ARRAY_TASK_ID/N)");
  sub->add_flag("--overwrite", args->overwrite, "Replace a set made from another config in --out");
  sub->add_option("--progress", args->progress, "bar (a line redrawn in place), log (a line per chunk), auto (bar on a terminal)")
      ->check(CLI::IsMember({"auto", "bar", "log"}))
      ->default_str("auto");
  auto run = [args, &global]() -> int {
    const fs::path cfgPath = fs::absolute(args->config);
    NaiveConfig cfg = parseNaiveConfig(args->config, {cfgPath.parent_path() / "materials", defaultMaterialsDir()});
    if (global.seedGiven) cfg.seed = global.seed;
    NaiveOptions opts;
    if (!args->shard.empty()) parseShard(args->shard, opts.shardIndex, opts.shardCount);
    opts.overwrite = args->overwrite;
    opts.progressBar = args->progress == "bar" || (args->progress == "auto" && stderrIsTerminal());
    spdlog::info("naive: {} -> {}: {} images in {} chunks of {}, {}-{} instances of {} objects, {}x{}{}, {}", args->config, args->out, cfg.images,
                 cfg.images / cfg.imagesPerChunk, cfg.imagesPerChunk, cfg.minInstances, cfg.maxInstances, cfg.objects.size(), cfg.k.width, cfg.k.height,
                 opts.shardCount > 1 ? fmt::format(", shard {}/{}", opts.shardIndex, opts.shardCount) : "", threadsText());
    const NaiveStats st = runNaive(cfg, args->out, opts);
    if (st.images)
      spdlog::info("naive: {} images ({} instances) in {:.1f} s: {:.0f} images per hour", st.images, st.instances, st.seconds, st.images / st.seconds * 3600);
    if (st.claimedElsewhere) spdlog::info("naive: {} chunks were being made by another process: left to it", st.claimedElsewhere);
    if (st.cocoWritten) spdlog::info("naive: {} is complete (coco_annotations.json written)", args->out);
    else spdlog::info("naive: {} chunks still missing ({}); run again or `binsynth finalize`", st.incomplete.size(), sceneList(st.incomplete));
    return 0;
  };
  return {sub, run};
}

}  // namespace binsynth
