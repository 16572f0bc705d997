// binsynth drop CONFIG.yaml --out DIR: settle N parts in a bin and write their poses.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "config/camera_config.h"
#include "config/material_library.h"
#include "config/physics_config.h"
#include "core/atomic_file.h"
#include "core/rng.h"
#include "dataset/render_output.h"
#include "jobs/part_physics.h"
#include "assets/appearance.h"
#include "jobs/pile_scene.h"
#include "render/embree_scene.h"
#include "render/ground_truth.h"
#include "render/preview_shading.h"

namespace binsynth {
namespace fs = std::filesystem;
using nlohmann::json;

Command addDropCommand(CLI::App& app, const GlobalOptions& global) {
  struct Args {
    std::string config, out, cache;
    bool noRender = false, noCache = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("drop", "Drop N parts into a bin with Bullet until they settle; write poses (and a preview render)");
  sub->add_option("config", args->config, "Drop config YAML (see docs/physics.md)")->required();
  sub->add_option("--out", args->out, "Output folder")->required()->check(nonEmptyPath());
  sub->add_option("--cache", args->cache, "Collision piece cache folder (default $XDG_CACHE_HOME/binsynth or ~/.cache/binsynth)");
  sub->add_flag("--no-cache", args->noCache, "Do not read or write the collision piece cache");
  sub->add_flag("--no-render", args->noRender, "Skip the preview render of the settled pile");
  auto run = [args, &global]() -> int {
    const YamlNode root = YamlNode::loadFile(args->config);
    root.allowOnly({"seed", "part", "count", "bin", "drop", "simulation", "decomposition", "render"});
    const PartConfig part = parsePartConfig(root["part"]);
    std::string binMaterial;
    const BinSpec bin = parseBinSpec(root["bin"], &binMaterial);
    DropSpec spec;
    const uint64_t seed = global.seedGiven ? global.seed : static_cast<uint64_t>(root.getIntIn("seed", 1, 0, INT64_MAX));
    const auto [lo, hi] = parseCountRange(root["count"]);
    Rng countRng(deriveSeed(seed, 0, "part-count"));
    spec.count = static_cast<int>(countRng.uniformInt(lo, hi));
    spec.seed = deriveSeed(seed, 0, "drop");
    auto dropNode = root.optional("drop");
    auto simNode = root.optional("simulation");
    parseDropSettings(dropNode ? &*dropNode : nullptr, simNode ? &*simNode : nullptr, spec);
    auto decNode = root.optional("decomposition");
    const DecompositionParams dec = parseDecomposition(decNode ? &*decNode : nullptr);
    MaterialLibrary library({fs::path(args->config).parent_path() / "materials", defaultMaterialsDir()});
    const Material partMat = library.preset(part.material, root["part"]), binMat = library.preset(binMaterial, root["bin"]),
                   floorMat = library.preset("matte_floor", root);
    PinholeCamera camera = overheadCamera(bin, 640, 480, 300.0);
    if (auto r = root.optional("render")) {
      r->allowOnly({"camera"}, " for render");
      if (auto c = r->optional("camera")) camera = parseCamera(*c);
    }

    const fs::path cache = args->noCache ? fs::path() : (args->cache.empty() ? defaultCacheDir() : fs::path(args->cache));
    checkModelFitsBin(*part.model, bin);
    const PartPhysics phys = makePartPhysics(part, dec, cache);
    const DropResult res = dropParts(phys, bin, spec);
    spdlog::info("dropped {} parts in {} waves: {} kept, {} removed, {:.2f} s simulated in {} steps, {:.2f} s wall, settled: {}",
                 spec.count, res.waves, res.worldFromModel.size(), res.removed.size(), res.simulatedSeconds, res.steps, res.wallSeconds,
                 res.settled ? "yes" : "no");
    spdlog::info("render-mesh penetration: part-part max {:.3f} mm (p99 {:.3f} mm), part-bin max {:.3f} mm; pile top {:.1f} mm",
                 res.maxPenetrationParts, res.p99PenetrationParts, res.maxPenetrationBin, res.pileTop);
    for (const auto& r : res.removed) spdlog::warn("removed part {}: {}", r.spawnIndex, r.reason);

    ensureDirectory(args->out);
    json j;
    j["seed"] = seed;
    j["count_requested"] = spec.count;
    j["units"] = "mm";
    j["pose_convention"] = "world_from_model: p_world = R p_model + t, R row-major; world z up, bin floor top at z = 0";
    j["parts"] = json::array();
    for (size_t i = 0; i < res.worldFromModel.size(); ++i) {
      const Rigid3d& x = res.worldFromModel[i];
      json p;
      p["index"] = i;
      p["spawn_index"] = res.spawnIndex[i];
      p["obj_id"] = part.objId;
      json r = json::array();
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) r.push_back(x.linear()(a, b));
      p["R"] = r;
      p["t"] = {x.translation().x(), x.translation().y(), x.translation().z()};
      j["parts"].push_back(p);
    }
    j["removed"] = json::array();
    for (const auto& r : res.removed) j["removed"].push_back({{"spawn_index", r.spawnIndex}, {"reason", r.reason}});
    j["stats"] = {{"waves", res.waves}, {"steps", res.steps}, {"simulated_seconds", res.simulatedSeconds},
                  {"settled", res.settled},  // no wall time here: the file must be byte-identical run to run
                  {"max_penetration_part_part_mm", res.maxPenetrationParts}, {"max_penetration_part_bin_mm", res.maxPenetrationBin},
                  {"p99_penetration_part_part_mm", res.p99PenetrationParts}, {"pile_top_mm", res.pileTop},
                  {"collision_method", phys.geometry.method}, {"collision_pieces", phys.geometry.pieces.size()},
                  {"collision_coverage_worst_mm", phys.geometry.coverage.worst}, {"warnings", res.warnings}};
    if (!args->noRender) {
      const Scene scene = buildPileScene({part.model, part.objId, partMat, partMaterials(*part.model, partMat, FileAppearance::Use)}, res.worldFromModel, bin, binMat, floorMat, camera);
      EmbreeDevice device;
      EmbreeScene es(device, scene);
      const GroundTruth gt = renderGroundTruth(es);
      writeRenderOutput(fs::path(args->out) / "render", scene, gt, shadePreview(scene, gt), 0.1, true);
    }
    writeTextFileAtomically(fs::path(args->out) / "poses.json", j.dump(2) + "\n");
    return 0;
  };
  return {sub, run};
}

}  // namespace binsynth
