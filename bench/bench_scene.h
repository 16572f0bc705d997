#pragma once
// Benchmark scenes: a bin holding N copies of a part in a dense, non-physical heap (random
// positions in layers, random orientations), camera straight above. Deterministic per seed.
#include <memory>
#include <string>

#include "assets/model_loader.h"
#include "assets/primitives.h"
#include "core/rng.h"
#include "scene/scene.h"

namespace binsynth::bench {

struct BinPileSpec {
  int parts = 300;
  int width = 640, height = 480;
  double cameraHeight = 300;            // mm above the bin floor
  Vec3d binInner{400, 300, 120};        // mm
  uint64_t seed = 1;
};

inline Rigid3d randomPose(Rng& rng, const Vec3d& lo, const Vec3d& hi) {
  // Uniform rotation from a normalised 4D Gaussian-free construction (Shoemake).
  const double u1 = rng.uniform(), u2 = rng.uniform() * 2 * 3.14159265358979323846, u3 = rng.uniform() * 2 * 3.14159265358979323846;
  const Eigen::Quaterniond q(std::sqrt(u1) * std::cos(u3), std::sqrt(1 - u1) * std::sin(u2), std::sqrt(1 - u1) * std::cos(u2),
                             std::sqrt(u1) * std::sin(u3));
  Rigid3d x = Rigid3d::Identity();
  x.linear() = q.normalized().toRotationMatrix();
  for (int i = 0; i < 3; ++i) x.translation()[i] = rng.uniform(lo[i], hi[i]);
  return x;
}

inline Scene makeBinPileScene(const std::shared_ptr<const Model>& part, const BinPileSpec& spec) {
  Scene s;
  s.camera.intrinsics.width = spec.width;
  s.camera.intrinsics.height = spec.height;
  // Field of view just covering the bin's inner footprint at the floor.
  s.camera.intrinsics.fx = s.camera.intrinsics.fy = spec.width * spec.cameraHeight / spec.binInner.x();
  s.camera.intrinsics.cx = (spec.width - 1) / 2.0;
  s.camera.intrinsics.cy = (spec.height - 1) / 2.0;
  s.camera.worldFromCam = Rigid3d::Identity();
  s.camera.worldFromCam.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  s.camera.worldFromCam.translation() = Vec3d(0, 0, spec.cameraHeight);
  Material grey;
  grey.name = "grey_abs";
  grey.baseColor = Vec3f(0.3f, 0.3f, 0.31f);
  grey.roughness = 0.45f;
  const int partMat = s.addMaterial(grey);
  Material blue;
  blue.name = "blue_bin";
  blue.baseColor = Vec3f(0.03f, 0.12f, 0.42f);
  const int binMat = s.addMaterial(blue);
  Model bin;
  bin.source = "primitive:bin";
  bin.parts.push_back({makeBin(spec.binInner, 8.0), -1});
  s.models.push_back(std::make_shared<const Model>(std::move(bin)));
  s.models.push_back(part);
  s.addInstance("bin", 0, Rigid3d::Identity(), binMat).annotated = false;
  Rng rng(deriveSeed(spec.seed, 0, "bench-pile"));
  const Aabb3d b = part->bounds();
  const double r = 0.5 * b.size().norm();
  const double layerArea = spec.binInner.x() * spec.binInner.y();
  const double heapHeight = std::max(2 * r, spec.parts * b.size().prod() * 2.5 / layerArea);  // loose packing
  const Vec3d lo(-spec.binInner.x() / 2 + r, -spec.binInner.y() / 2 + r, r * 0.5);
  const Vec3d hi(spec.binInner.x() / 2 - r, spec.binInner.y() / 2 - r, r * 0.5 + heapHeight);
  for (int i = 0; i < spec.parts; ++i) {
    Rigid3d worldFromPart = randomPose(rng, lo, hi);
    worldFromPart.translation() -= worldFromPart.linear() * b.center();
    s.addInstance("part" + std::to_string(i), 1, worldFromPart, partMat, 1);
  }
  return s;
}

}  // namespace binsynth::bench
