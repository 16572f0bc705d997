#include "jobs/pile_scene.h"

#include "assets/primitives.h"
#include "physics/bin_boxes.h"

namespace binsynth {


Scene buildPileScene(const std::vector<PileModel>& types, const std::vector<PlacedPart>& parts, const BinSpec& bin,
                     const Material& binMaterial, const Material& floorMaterial, const PinholeCamera& camera) {
  Scene s;
  s.camera = camera;
  std::vector<std::vector<int>> typeMat;  // per type, the material of each model part
  for (const PileModel& t : types) {
    std::vector<int> mats;
    if (t.partMaterials.empty()) mats.assign(t.model->parts.size(), s.addMaterial(t.material));
    else for (const Material& m : t.partMaterials) mats.push_back(s.addMaterial(m));
    typeMat.push_back(mats);
  }
  const int binMat = s.addMaterial(binMaterial);
  const int floorMat = s.addMaterial(floorMaterial);
  auto primitive = [](TriangleMesh mesh, const char* name) {
    Model m;
    m.source = std::string("primitive:") + name;
    m.parts.push_back({std::move(mesh), -1});
    return std::make_shared<const Model>(std::move(m));
  };
  s.models.push_back(bin.mesh ? bin.mesh : primitive(bin.wallSlopeDeg > 0 ? binBoxesMesh(bin) : makeBin(bin.innerSize, bin.wall), "bin"));
  const Vec2d floor = floorPlaneSize(bin);
  s.models.push_back(primitive(makePlane(floor.x(), floor.y()), "plane"));
  for (const PileModel& t : types) s.models.push_back(t.model);
  s.addInstance("bin", 0, Rigid3d::Identity(), binMat).annotated = false;
  Rigid3d floorPose = Rigid3d::Identity();
  floorPose.translation().z() = -bin.wall;
  s.addInstance("floor", 1, floorPose, floorMat).annotated = false;
  for (size_t i = 0; i < parts.size(); ++i) {
    const int t = parts[i].type;
    s.addInstance("part" + std::to_string(i), 2 + t, parts[i].worldFromModel, typeMat[t][0], types[t].objId).partMaterials = typeMat[t];
  }
  return s;
}

Scene buildPileScene(const PileModel& type, const std::vector<Rigid3d>& worldFromModel, const BinSpec& bin, const Material& binMaterial,
                     const Material& floorMaterial, const PinholeCamera& camera) {
  std::vector<PlacedPart> parts;
  for (const Rigid3d& pose : worldFromModel) parts.push_back({0, pose});
  return buildPileScene({type}, parts, bin, binMaterial, floorMaterial, camera);
}

Vec2d floorPlaneSize(const BinSpec& bin) { return {20 * bin.innerSize.x(), 20 * bin.innerSize.y()}; }

PinholeCamera overheadCamera(const BinSpec& bin, int width, int height, double heightMm) {
  PinholeCamera c;
  c.intrinsics.width = width;
  c.intrinsics.height = height;
  const double wall = 2 * bin.wall;
  const double f = std::min(width * heightMm / (bin.innerSize.x() + wall), height * heightMm / (bin.innerSize.y() + wall));
  c.intrinsics.fx = c.intrinsics.fy = f;
  c.intrinsics.cx = (width - 1) / 2.0;
  c.intrinsics.cy = (height - 1) / 2.0;
  c.worldFromCam = worldFromCamLookAt(Vec3d(0, 0, heightMm), Vec3d::Zero(), Vec3d(0, 1, 0));
  return c;
}

}  // namespace binsynth
