#pragma once
// Posed models traced alone, without a scene: which object each pixel of a K-sized image shows,
// and where. Only pixels inside the convex hull of each projected model box are traced, against
// the model's own BVH in its own frame (no top-level rebuild per pose); the nearest hit wins.
// Rays go through integer pixel centres (PinholeIntrinsics::camRayThrough), so t is depth z (mm).
// Used by AAE crops (codebook/) and by pose-hypothesis rendering (render/pose_render.h).
#include <cstdint>
#include <vector>

#include "render/embree_scene.h"
#include "scene/camera.h"

namespace binsynth {

// A model of the EmbreeScene (scene model index) at a pose in the OpenCV camera frame.
struct PlacedObject {
  int model = 0;
  Rigid3d camFromModel = Rigid3d::Identity();
};

// Per-pixel hits in a rectangle [x0, x0 + w) x [y0, y0 + h) of the full render.
struct PixelHits {
  int x0 = 0, y0 = 0, w = 0, h = 0;
  std::vector<float> t;         // 0 = no hit; else the ray parameter (= depth z in mm)
  std::vector<uint32_t> part;   // the hit object's model part (where t > 0)
  std::vector<uint32_t> prim;   // the triangle of that part
  std::vector<Vec2f> bary;      // Embree's (u, v): the hit is (1-u-v) p0 + u p1 + v p2
  std::vector<uint8_t> object;  // index into the traced object list (where t > 0)
  bool at(int x, int y, size_t& i) const {
    const int lx = x - x0, ly = y - y0;
    if (lx < 0 || ly < 0 || lx >= w || ly >= h) return false;
    i = static_cast<size_t>(ly) * w + lx;
    return t[i] > 0;
  }
};

// wholeCanvas: trace every pixel of the canvas (the reference path, for tests) instead of the
// projected hulls. At most 255 objects.
PixelHits traceObjects(const EmbreeScene& es, const std::vector<PlacedObject>& objects, const PinholeIntrinsics& k, int64_t* rays = nullptr,
                       bool wholeCanvas = false);

}  // namespace binsynth
