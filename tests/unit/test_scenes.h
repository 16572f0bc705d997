#pragma once
// Small programmatic scenes shared by the unit tests.
#include <memory>

#include "assets/primitives.h"
#include "render/ground_truth.h"
#include "scene/scene.h"

namespace binsynth::test {

inline PinholeIntrinsics smallIntrinsics(int w = 160, int h = 120, double f = 150.0) {
  PinholeIntrinsics k;
  k.width = w;
  k.height = h;
  k.fx = f;
  k.fy = f * 1.01;  // fx != fy catches swapped axes
  k.cx = (w - 1) / 2.0 + 0.3;
  k.cy = (h - 1) / 2.0 - 0.2;
  return k;
}

inline int addModel(Scene& s, TriangleMesh mesh) {
  Model m;
  m.source = "test";
  Model::Part p;
  p.mesh = std::move(mesh);
  m.parts.push_back(std::move(p));
  s.models.push_back(std::make_shared<const Model>(std::move(m)));
  return static_cast<int>(s.models.size()) - 1;
}

inline Rigid3d pose(const Vec3d& t, double angleDeg = 0, const Vec3d& axis = Vec3d::UnitZ()) {
  Rigid3d x = Rigid3d::Identity();
  x.linear() = Eigen::AngleAxisd(angleDeg * 3.14159265358979323846 / 180.0, axis.normalized()).toRotationMatrix();
  x.translation() = t;
  return x;
}

// Camera at the world origin looking along +z (world frame = camera frame).
inline Scene emptySceneAtOrigin(const PinholeIntrinsics& k) {
  Scene s;
  s.camera.intrinsics = k;
  s.camera.worldFromCam = Rigid3d::Identity();
  s.addMaterial(Material{});
  return s;
}

// The pixels instance `i` covers when the camera of `s` sees a canvas three times its image's
// size (same pose, principal point and lens): BOP's px_count_all, the slow way.
inline int64_t pixelsOnThreeTimesCanvas(const Scene& s, int i) {
  Scene big = s;
  PinholeIntrinsics& k = big.camera.intrinsics;
  const int w = k.width, h = k.height;
  k.width = 3 * w, k.height = 3 * h, k.cx += w, k.cy += h;
  EmbreeDevice dev;
  const EmbreeScene es(dev, big);
  GroundTruthOptions o;
  o.amodal = false;
  const GroundTruth gt = renderGroundTruth(es, o);
  int64_t count = 0;
  for (int32_t id : gt.instance) count += id == i;
  return count;
}

}  // namespace binsynth::test
