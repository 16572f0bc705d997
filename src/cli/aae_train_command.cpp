// binsynth aae-train [CONFIG.yaml] --out DIR [--model part.ply | --models DATASET/models] [--shard i/N]:
// Augmented Autoencoder training pairs (docs/aae.md).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "config/render_config.h"
#include "core/threads.h"
#include "config/aae_train_config.h"
#include "config/material_library.h"
#include "config/mesh_config.h"
#include "core/error.h"
#include "core/rng.h"

namespace binsynth {
namespace fs = std::filesystem;

namespace {

struct Args {
  std::string config, out, model, models, units = "mm", shard;
  long count = 0;
  bool overwrite = false;
};

void runOne(const YamlNode& root, const fs::path& out, const Args& a, const GlobalOptions& global, std::shared_ptr<const Model> model,
            const std::string& source, uint64_t objectKey) {
  AaeTrainJob job = parseAaeTrainConfig(root, {fs::path(root.file()).parent_path() / "materials", defaultMaterialsDir()}, model);
  if (!source.empty()) job.spec.modelSource = source;
  if (global.seedGiven) job.spec.seed = global.seed;
  if (objectKey) job.spec.seed = deriveSeed(job.spec.seed, objectKey, "aae-object");  // --models: each object its own rotations
  if (a.count > 0) job.spec.count = static_cast<size_t>(a.count);
  AaeTrainRun run;
  run.overwrite = a.overwrite;
  if (!a.shard.empty()) parseShard(a.shard, run.shardIndex, run.shardCount);
  nlohmann::json cfg = root.toJson();
  cfg["count"] = job.spec.count;  // what the command line changed
  cfg["model_source"] = job.spec.modelSource;
  run.configJson = cfg.dump();
  spdlog::info("aae-train: {} pairs of {} ({} occluders, {}), {}x{} crops -> {}{}, {}", job.spec.count, job.spec.modelSource, job.spec.occluders,
               job.spec.render.pathTraced ? "path tracer " + renderSummary(job.spec.render.pathTracer) : std::string("phong"),
               job.spec.render.cropSize, job.spec.render.cropSize, out.string(),
               run.shardCount > 1 ? fmt::format(", shard {}/{}", run.shardIndex, run.shardCount) : "", threadsText());
  const AaeTrainStats st = buildTrainingSet(job.models, job.spec, out, run);
  if (st.pairsMade)
    spdlog::info("aae-train: {} pairs in {:.2f} s ({:.0f} pairs per minute, {:.1f} Mrays)", st.pairsMade, st.seconds, st.pairsMade / st.seconds * 60,
                 st.rays / 1e6);
  if (st.complete) spdlog::info("aae-train: {} is complete", (out / "train.npz").string());
  else spdlog::info("aae-train: {} chunks are still to be made by other shards (the last one to finish joins them; or run this again)", st.chunksLeft);
}

// --models DIR: one training set per obj_id of DIR/models_info.json, in OUT/obj_XXXXXX/.
int forModels(const Args& a, const GlobalOptions& global) {
  const fs::path dir = fs::absolute(a.models);
  const std::vector<int> ids = bopModelIds(dir);
  const YamlNode root = a.config.empty() ? YamlNode::loadString("{}", "<defaults>") : YamlNode::loadFile(a.config);
  for (const int id : ids) {
    const fs::path mesh = dir / fmt::format("obj_{:06d}.ply", id);
    const YamlNode m = YamlNode::loadString("{mesh: '" + mesh.string() + "', units: mm}", "--models");
    const fs::path out = fs::path(a.out) / fmt::format("obj_{:06d}", id);
    runOne(root, out, a, global, loadMeshNode(m), mesh.string(), static_cast<uint64_t>(id));
  }
  return 0;
}

}  // namespace

Command addAaeTrainCommand(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("aae-train", "Augmented Autoencoder training pairs (train_x, mask_x, train_y in one .npz)");
  sub->add_option("config", args->config, "AAE training config YAML (see docs/aae.md); or use --model / --models");
  sub->add_option("--out", args->out, "Output folder (train.npz and the arrays beside it; OUT/obj_XXXXXX/ with --models)")->required()->check(nonEmptyPath());
  sub->add_option("--model", args->model, "The part's mesh (instead of the config's model)");
  sub->add_option("--units", args->units, "Units of --model (mm, cm, m)")->default_str("mm");
  sub->add_option("--models", args->models, "A BOP models folder: one training set per obj_id, in OUT/obj_XXXXXX/");
  sub->add_option("--count", args->count, "Pairs per object (overrides train.count; AAE's default is 20000)")->check(CLI::Range(1L, 100000000L));
  sub->add_option("--shard", args->shard, "i/N: make only chunks k with k % N == i; the last shard to finish joins them");
  sub->add_flag("--overwrite", args->overwrite, "Replace a training set of another config in --out");
  auto run = [args, &global]() -> int {
    if (!args->models.empty()) return forModels(*args, global);
    if (args->config.empty() && args->model.empty()) throw InputError("give a config file, --model or --models (see binsynth aae-train --help)");
    const YamlNode root = args->config.empty() ? YamlNode::loadString("{}", "<defaults>") : YamlNode::loadFile(args->config);
    std::shared_ptr<const Model> model;
    std::string source;
    if (!args->model.empty()) {
      source = fs::absolute(args->model).string();
      model = loadMeshNode(YamlNode::loadString("{mesh: '" + source + "', units: " + args->units + "}", "--model"));
    }
    runOne(root, args->out, *args, global, model, source, 0);
    return 0;
  };
  return {sub, run};
}

}  // namespace binsynth
