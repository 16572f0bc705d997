#pragma once
// The Embree view of a Scene: one bottom-level BVH per model (built once, however many copies),
// one instance per scene instance. Geometry ids: in a model's BVH, geomID = part index; in the
// top level, instID[0] = scene instance index.
#include <embree3/rtcore.h>

#include <limits>
#include <memory>
#include <vector>

#include "scene/scene.h"

namespace binsynth {

class EmbreeDevice {
 public:
  EmbreeDevice();
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;
  RTCDevice get() const { return device_; }
  // Throws if Embree reported an error since the last call.
  void check(const char* what) const;

 private:
  RTCDevice device_ = nullptr;
};

struct EmbreeBuildStats {
  double bottomSeconds = 0;  // all model BVHs
  double topSeconds = 0;     // instance level
  size_t triangles = 0;      // unique triangles (instanced once)
};

// Watertight: Embree's robust traversal, no rays slipping through shared edges (ground truth:
// masks and depth must have no seams). Fast: about 7 % faster traversal; a rare ray through an
// edge only adds noise to a path-traced image.
enum class BvhPrecision { Watertight, Fast };

class EmbreeScene {
 public:
  EmbreeScene(const EmbreeDevice& device, const Scene& scene, BvhPrecision precision = BvhPrecision::Watertight);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene top() const { return top_; }
  RTCScene model(int modelIndex) const { return models_.at(modelIndex); }
  const Aabb3d& modelBounds(int modelIndex) const { return bounds_.at(modelIndex); }  // computed once
  const Scene& scene() const { return scene_; }
  const EmbreeBuildStats& stats() const { return stats_; }

 private:
  const Scene& scene_;
  std::vector<RTCScene> models_;
  std::vector<Aabb3d> bounds_;
  RTCScene top_ = nullptr;
  EmbreeBuildStats stats_;
};

// Flush-to-zero / denormals-are-zero for the calling thread (Embree wants it in every tracer).
void setTracingFloatMode();

// The active-lane mask of a 16-wide packet (Embree wants it 64-byte aligned).
struct alignas(64) Valid16 {
  int v[16];
};

// Fills an Embree ray (mask, flags and ids initialised as Embree requires).
inline void initRayHit(RTCRayHit& rh, const float org[3], const float dir[3], float tnear, float tfar) {
  rh.ray.org_x = org[0];
  rh.ray.org_y = org[1];
  rh.ray.org_z = org[2];
  rh.ray.dir_x = dir[0];
  rh.ray.dir_y = dir[1];
  rh.ray.dir_z = dir[2];
  rh.ray.tnear = tnear;
  rh.ray.tfar = tfar;
  rh.ray.time = 0;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

// Fills lane j of a 16-wide packet the same way (tnear 0, tfar infinity).
inline void initRayHitLane(RTCRayHit16& p, int j, const float org[3], const float dir[3]) {
  p.ray.org_x[j] = org[0];
  p.ray.org_y[j] = org[1];
  p.ray.org_z[j] = org[2];
  p.ray.dir_x[j] = dir[0];
  p.ray.dir_y[j] = dir[1];
  p.ray.dir_z[j] = dir[2];
  p.ray.tnear[j] = 0.0f;
  p.ray.tfar[j] = std::numeric_limits<float>::infinity();
  p.ray.time[j] = 0.0f;
  p.ray.mask[j] = 0xFFFFFFFFu;
  p.ray.id[j] = 0;
  p.ray.flags[j] = 0;
  p.hit.geomID[j] = p.hit.primID[j] = p.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
}

}  // namespace binsynth
