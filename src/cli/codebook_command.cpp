// binsynth codebook [CONFIG.yaml] --out DIR [--model part.ply ...]: AAE-style codebooks.
#include <spdlog/spdlog.h>

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "core/threads.h"
#include "config/codebook_config.h"
#include "config/material_library.h"
#include "core/error.h"

namespace binsynth {
namespace fs = std::filesystem;

namespace {

struct Args {
    std::string config, out, model, models, units = "mm", grid = "icosphere";
    double spacing = 5;
    long count = 0;
};

std::string shorthandYaml(const Args& a, const std::string& mesh, const std::string& units) {
  std::string yaml = "model: {mesh: '" + mesh + "', units: " + units + "}\ngrid: {type: " + a.grid;
  if (a.grid != "aae") yaml += a.count > 0 ? ", count: " + std::to_string(a.count) : ", spacing_deg: " + std::to_string(a.spacing);
  return yaml + "}\n";
}

void runOne(const YamlNode& root, const fs::path& out, const GlobalOptions& global) {
  CodebookJob job = parseCodebookConfig(root, {fs::path(root.file()).parent_path() / "materials", defaultMaterialsDir()});
  if (global.seedGiven) job.spec.seed = global.seed;
  const CodebookStats st = buildCodebook(job.model, job.spec, out);
  spdlog::info("codebook: {} crops in {:.2f} s on {} ({:.3f} ms per crop, {:.1f} Mrays), measured covering radius {:.2f} deg (predicted {:.2f})",
               st.entries, st.seconds, threadsText(), 1e3 * st.seconds / std::max<size_t>(1, st.entries), st.rays / 1e6, st.coveringDeg,
               job.spec.grid.predictedCoveringDeg);
  if (st.emptyEntries) spdlog::warn("{} entries show nothing (the object is outside the view at that rotation?)", st.emptyEntries);
}

// --models DIR: every obj_id of DIR/models_info.json, its mesh (mm) and symmetries; the config's
// grid and render settings (its model and symmetry are replaced), or the shorthand's.
int codebooksForModels(const Args& a, const GlobalOptions& global) {
  const fs::path dir = fs::absolute(a.models), info = dir / "models_info.json";
  const std::vector<int> ids = bopModelIds(dir);
  const YamlNode base = a.config.empty() ? YamlNode::loadString(shorthandYaml(a, "-", "mm"), "--models") : YamlNode::loadFile(a.config);
  for (const int id : ids) {
    YAML::Node n = YAML::Clone(base.raw());
    n["model"] = YAML::Load("{mesh: '" + (dir / fmt::format("obj_{:06d}.ply", id)).string() + "', units: mm}");
    n["symmetry"] = YAML::Load("{models_info: '" + info.string() + "', obj_id: " + std::to_string(id) + "}");
    const fs::path out = fs::path(a.out) / fmt::format("obj_{:06d}", id);
    spdlog::info("codebook for obj_id {} -> {}", id, out.string());
    runOne(YamlNode(n, std::make_shared<const std::string>(base.file()), ""), out, global);
  }
  return 0;
}

}  // namespace

Command addCodebookCommand(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("codebook", "Render a part from rotations covering SO(3) (Augmented Autoencoder codebook)");
  sub->add_option("config", args->config, "Codebook config YAML (see docs/codebook.md); or use --model");
  sub->add_option("--out", args->out, "Output folder")->required()->check(nonEmptyPath());
  sub->add_option("--model", args->model, "Shorthand: the part's mesh, with every other setting at its default");
  sub->add_option("--models", args->models,
                  "A BOP models folder (a dataset's models/): one codebook per obj_id in OUT/obj_XXXXXX/, with its models_info symmetries; "
                  "grid and render settings from CONFIG if given");
  sub->add_option("--units", args->units, "Units of --model (mm, cm, m)");
  sub->add_option("--grid", args->grid, "Shorthand grid: icosphere (balanced), aae, healpix")->check(CLI::IsMember({"icosphere", "aae", "healpix"}));
  sub->add_option("--spacing", args->spacing, "Shorthand: wanted covering radius in degrees")->check(finiteRange(0.5, 90));
  sub->add_option("--count", args->count, "Shorthand: wanted number of rotations (instead of --spacing)")->check(CLI::Range(1L, 50'000'000L));
  auto run = [args, &global]() -> int {
    if (!args->models.empty()) return codebooksForModels(*args, global);
    if (args->config.empty() == args->model.empty()) throw InputError("give either a config file or --model (see binsynth codebook --help)");
    YamlNode root = YamlNode::loadString("{}", "<defaults>");
    if (!args->config.empty()) {
      root = YamlNode::loadFile(args->config);
    } else {
      root = YamlNode::loadString(shorthandYaml(*args, fs::absolute(args->model).string(), args->units), "--model");
    }
    runOne(root, args->out, global);
    return 0;
  };
  return {sub, run};
}

}  // namespace binsynth
