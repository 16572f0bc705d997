// binsynth score: the study's depth-error score of pose hypotheses (render/pose_render.h) for
// users without Python: a depth PNG, a predicted mask PNG and poses in the BOP results CSV.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>

#include "assets/model_loader.h"
#include "cli/commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "dataset/bop_results.h"
#include "image/image_io.h"
#include "render/pose_render.h"

namespace binsynth {
namespace fs = std::filesystem;

namespace {

struct ScoreArgs {
  std::string model, units = "mm", depth, mask, poses, out, camera, k;
  double depthScale = 0, margin = 0;
  int sceneId = -1, imId = -1, objId = -1;
};

// K from --K "fx fy cx cy" or a BOP camera.json (fx, fy, cx, cy); the size is the depth image's.
PinholeIntrinsics intrinsicsOf(const ScoreArgs& a, int width, int height) {
  PinholeIntrinsics k;
  k.width = width, k.height = height;
  if (!a.k.empty()) {
    std::istringstream in(a.k);
    if (!(in >> k.fx >> k.fy >> k.cx >> k.cy) || !(in >> std::ws).eof()) throw InputError("--K: expected four numbers \"fx fy cx cy\", got '" + a.k + "'");
  } else {
    std::ifstream in(a.camera);
    if (!in) throw InputError("--camera " + a.camera + ": cannot open the file");
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(in);
      k.fx = j.at("fx").get<double>(), k.fy = j.at("fy").get<double>(), k.cx = j.at("cx").get<double>(), k.cy = j.at("cy").get<double>();
    } catch (const std::exception& e) {
      throw InputError("--camera " + a.camera + ": not a BOP camera.json with fx, fy, cx, cy (" + e.what() + ")");
    }
  }
  const std::string problem = intrinsicsProblem(k);
  if (!problem.empty()) throw InputError((a.k.empty() ? "--camera " + a.camera : std::string("--K")) + ": " + problem);
  return k;
}

int runScore(const ScoreArgs& a) {
  if (a.k.empty() == a.camera.empty()) throw InputError("--K or --camera: give exactly one of them");
  const ImageU16 depth16 = readImageU16(a.depth);
  if (depth16.channels != 1) throw InputError(fmt::format("--depth {}: {} channels, expected a 1-channel 16-bit PNG", a.depth, depth16.channels));
  const ImageU8 mask8 = readImageU8(a.mask);
  if (mask8.width != depth16.width || mask8.height != depth16.height)
    throw InputError(fmt::format("--mask {}: {}x{}, but the depth image is {}x{}", a.mask, mask8.width, mask8.height, depth16.width, depth16.height));
  const PinholeIntrinsics k = intrinsicsOf(a, depth16.width, depth16.height);
  ModelLoadOptions mo;
  try {
    mo.units = parseLengthUnit(a.units);
  } catch (const std::exception&) {
    throw InputError("--units " + a.units + ": must be mm, cm or m");
  }
  const auto model = std::make_shared<const Model>(loadModel(a.model, mo));
  std::vector<BopResult> rows;
  for (const BopResult& r : readBopResults(a.poses))
    if ((a.sceneId < 0 || r.sceneId == a.sceneId) && (a.imId < 0 || r.imId == a.imId) && (a.objId < 0 || r.objId == a.objId)) rows.push_back(r);
  std::vector<float> observed(depth16.pixels.size());
  for (size_t i = 0; i < observed.size(); ++i) observed[i] = static_cast<float>(depth16.pixels[i] * a.depthScale);
  std::vector<uint8_t> mask(observed.size());
  for (size_t i = 0; i < mask.size(); ++i) mask[i] = mask8.pixels[i * mask8.channels] != 0;
  std::vector<Rigid3d> poses;
  for (const BopResult& r : rows) poses.push_back(r.camFromModel);
  const auto t0 = std::chrono::steady_clock::now();
  const PoseRenderer renderer(model);
  const std::vector<PoseScore> scores = renderer.score(observed.data(), mask.data(), poses, k, a.margin);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::string csv = "scene_id,im_id,obj_id,score,R,t,time,e,n,mean,overlap\n";
  for (size_t i = 0; i < rows.size(); ++i)
    csv += fmt::format("{},{:.9g},{},{:.9g},{:.9g}\n", rows[i].text, scores[i].e, scores[i].n, scores[i].mean, scores[i].overlap);
  writeTextFileAtomically(a.out, csv);
  spdlog::info("scored {} poses of {} in {:.1f} ms (BVH included) -> {}", rows.size(), a.model, seconds * 1e3, a.out);
  return 0;
}

}  // namespace

Command addScoreCommand(CLI::App& app, const GlobalOptions&) {
  auto a = std::make_shared<ScoreArgs>();
  CLI::App* sub = app.add_subcommand("score", "Depth-error score of pose hypotheses against an observed depth image (docs/python.md, \"Pose hypotheses\")");
  sub->add_option("--model", a->model, "Mesh of the object (PLY, OBJ, STL, glTF)")->required()->check(CLI::ExistingFile);
  sub->add_option("--units", a->units, "Units of --model (mm, cm, m)")->default_str("mm");
  sub->add_option("--depth", a->depth, "Observed depth: 16-bit PNG (0 = no depth)")->required()->check(CLI::ExistingFile);
  sub->add_option("--depth-scale", a->depthScale, "mm per depth PNG unit (BOP's depth_scale)")->required()->check(finiteRange(1e-9, 1e6));
  sub->add_option("--mask", a->mask, "Predicted mask: 8-bit PNG, nonzero = the object (A1), same size as --depth")->required()->check(CLI::ExistingFile);
  sub->add_option("--K", a->k, "Intrinsics \"fx fy cx cy\" (pixel centres at integers)");
  sub->add_option("--camera", a->camera, "Or a BOP camera.json with fx, fy, cx, cy");
  sub->add_option("--poses", a->poses, "Pose hypotheses: BOP results CSV (scene_id,im_id,obj_id,score,R,t,time; mm)")->required()->check(CLI::ExistingFile);
  sub->add_option("--margin", a->margin, "m (mm): pixels with |observed - rendered| >= m are left out (A2)")->required()->check(finiteRange(1e-9, 1e9));
  sub->add_option("--scene-id", a->sceneId, "Only rows of this scene_id")->check(CLI::Range(0, 2147483647));
  sub->add_option("--im-id", a->imId, "Only rows of this im_id")->check(CLI::Range(0, 2147483647));
  sub->add_option("--obj-id", a->objId, "Only rows of this obj_id")->check(CLI::Range(0, 2147483647));
  sub->add_option("--out", a->out, "CSV: the input rows with e, n, mean (e / n), overlap (n / |A3|)")->required()->check(nonEmptyPath());
  return {sub, [a]() { return runScore(*a); }};
}

}  // namespace binsynth
