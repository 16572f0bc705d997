// binsynth codebook [CONFIG.yaml] --out DIR [--model part.ply ...]: AAE-style codebooks.
#include <spdlog/spdlog.h>

#include <filesystem>

#include "cli/commands.h"
#include "config/codebook_config.h"
#include "config/material_library.h"

namespace binsynth {
namespace fs = std::filesystem;

Command addCodebookCommand(CLI::App& app, const GlobalOptions& global) {
  struct Args {
    std::string config, out, model, units = "mm", grid = "icosphere";
    double spacing = 5;
    long count = 0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("codebook", "Render a part from rotations covering SO(3) (Augmented Autoencoder codebook)");
  sub->add_option("config", args->config, "Codebook config YAML (see docs/codebook.md); or use --model");
  sub->add_option("--out", args->out, "Output folder")->required()->check(nonEmptyPath());
  sub->add_option("--model", args->model, "Shorthand: the part's mesh, with every other setting at its default");
  sub->add_option("--units", args->units, "Units of --model (mm, cm, m)");
  sub->add_option("--grid", args->grid, "Shorthand grid: icosphere (balanced), aae, healpix")->check(CLI::IsMember({"icosphere", "aae", "healpix"}));
  sub->add_option("--spacing", args->spacing, "Shorthand: wanted covering radius in degrees")->check(CLI::Range(0.5, 90.0));
  sub->add_option("--count", args->count, "Shorthand: wanted number of rotations (instead of --spacing)");
  auto run = [args, &global]() -> int {
    if (args->config.empty() == args->model.empty()) throw InputError("give either a config file or --model (see binsynth codebook --help)");
    YamlNode root = YamlNode::loadString("{}", "<defaults>");
    if (!args->config.empty()) {
      root = YamlNode::loadFile(args->config);
    } else {
      const fs::path model = fs::absolute(args->model);
      std::string yaml = "model: {mesh: '" + model.string() + "', units: " + args->units + "}\ngrid: {type: " + args->grid;
      if (args->grid != "aae") yaml += args->count > 0 ? ", count: " + std::to_string(args->count) : ", spacing_deg: " + std::to_string(args->spacing);
      yaml += "}\n";
      root = YamlNode::loadString(yaml, "--model");
    }
    CodebookJob job = parseCodebookConfig(root, {fs::path(root.file()).parent_path() / "materials", defaultMaterialsDir()});
    if (global.seedGiven) job.spec.seed = global.seed;
    const CodebookStats st = buildCodebook(job.model, job.spec, args->out);
    spdlog::info("codebook: {} crops in {:.2f} s ({:.3f} ms per crop, {:.1f} Mrays), measured covering radius {:.2f} deg (predicted {:.2f})",
                 st.entries, st.seconds, 1e3 * st.seconds / std::max<size_t>(1, st.entries), st.rays / 1e6, st.coveringDeg,
                 job.spec.grid.predictedCoveringDeg);
    if (st.emptyEntries) spdlog::warn("{} entries show nothing (the object is outside the view at that rotation?)", st.emptyEntries);
    return 0;
  };
  return {sub, run};
}

}  // namespace binsynth
