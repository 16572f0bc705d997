#include "dataset/pile_check.h"

#include <fmt/format.h>

#include <fstream>

#include "physics/mesh_penetration.h"

namespace binsynth {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

Rigid3d poseOf(const json& r9, const json& t3) {
  Rigid3d x = Rigid3d::Identity();
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) x.linear()(a, b) = r9[a * 3 + b].get<double>();
  x.translation() = Vec3d(t3[0].get<double>(), t3[1].get<double>(), t3[2].get<double>());
  return x;
}

// Re-measured depths may exceed the recorded ones by the rounding of the written poses.
constexpr double kSlack = 0.05;

}  // namespace

PileCheck checkPile(const fs::path& sceneDir, const json& sceneCamera, const json& sceneGt,
                    const std::function<std::shared_ptr<const PartSurface>(int)>& surfaceOf) {
  PileCheck c;
  std::ifstream in(sceneDir / "scene_physics.json");
  if (!in) return c;
  json rec;
  try {
    in >> rec;
    c.recorded = true;
    c.recordedPartPart = rec.at("max_penetration_part_part_mm").get<double>();
    c.recordedPartBin = rec.at("max_penetration_part_bin_mm").get<double>();
  } catch (const std::exception& e) {
    c.problems.push_back((sceneDir / "scene_physics.json").string() + ": unreadable: " + e.what());
    return c;
  }
  if (sceneGt.empty()) return c;
  const std::string view = sceneGt.begin().key();
  const json& cam = sceneCamera.value(view, json());
  const bool haveWorld = cam.contains("cam_R_w2c") && cam.contains("cam_t_w2c");
  const Rigid3d worldFromCam = haveWorld ? poseOf(cam["cam_R_w2c"], cam["cam_t_w2c"]).inverse(Eigen::Isometry) : Rigid3d::Identity();
  std::vector<std::shared_ptr<const PartSurface>> keep;
  std::vector<const PartSurface*> surfaces;
  std::vector<Rigid3d> worldFromModel;
  for (const json& e : sceneGt.begin().value()) {
    auto s = surfaceOf(e.value("obj_id", -1));
    if (!s) return c;  // the validator reports unloadable models itself
    keep.push_back(s);
    surfaces.push_back(s.get());
    worldFromModel.push_back(worldFromCam * poseOf(e["cam_R_m2c"], e["cam_t_m2c"]));
  }
  BinSpec bin;
  bool haveBin = false;
  if (haveWorld && rec.contains("bin") && !rec["bin"].value("mesh", false)) {
    const json& b = rec["bin"];
    bin.innerSize = Vec3d(b["inner_size_mm"][0].get<double>(), b["inner_size_mm"][1].get<double>(), b["inner_size_mm"][2].get<double>());
    bin.wall = b["wall_mm"].get<double>();
    bin.wallSlopeDeg = b.value("wall_slope_deg", 0.0);
    haveBin = true;
  }
  const double limit = rec.value("max_penetration_limit_mm", 0.5);
  const MeshPenetrationReport r = measureMeshPenetration(surfaces, worldFromModel, bin, limit);
  c.partPart = r.maxPartPart;
  c.partBin = haveBin ? r.maxPartBin : 0.0;
  const std::string where = sceneDir.string() + " image " + view;
  for (const auto& [i, j, d] : r.overlaps)
    if (d > limit + kSlack) c.problems.push_back(where + fmt::format(": the render meshes of gt {} and gt {} interpenetrate by {:.2f} mm", i, j, d));
  if (haveBin)
    for (size_t i = 0; i < r.partBin.size(); ++i)
      if (r.partBin[i] > limit + kSlack) c.problems.push_back(where + fmt::format(": gt {} lies {:.2f} mm inside the bin", i, r.partBin[i]));
  // The record covers distractors too, so it may be deeper than the annotated parts alone.
  if (c.partPart > c.recordedPartPart + kSlack || c.partBin > c.recordedPartBin + kSlack)
    c.problems.push_back(where + fmt::format(": scene_physics.json records overlaps of {:.3f} mm (parts) / {:.3f} mm (bin), re-measured {:.3f} / {:.3f} mm",
                                             c.recordedPartPart, c.recordedPartBin, c.partPart, c.partBin));
  return c;
}

}  // namespace binsynth
