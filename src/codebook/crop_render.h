#pragma once
// The building blocks of AAE-style crops (docs/codebook.md, "Crops: the reference conventions"),
// shared by codebooks and AAE training pairs:
//   traceObjects  which object each pixel of the full K-sized render shows, and where (only
//                 pixels inside the convex hull of each projected model box are traced, against
//                 the model's own BVH in its own frame; the nearest hit wins);
//   referenceBox  AAE's calc_2d_bbox of one object's pixels (grown by 1 px, clipped);
//   cropWindow    AAE's extract_square_patch window, optionally shifted (training offsets);
//   renderCrop    the S x S nearest-neighbour crop, Phong-shaded or path-traced, BGR.
#include <array>
#include <cstdint>
#include <vector>

#include "assets/material.h"
#include "render/embree_scene.h"
#include "render/path_tracer.h"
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
  std::vector<Vec3f> nModel;    // interpolated normal in the hit object's model frame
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

struct PixelBox {
  int x = 0, y = 0, w = 0, h = 0;
  bool empty = true;
};
// The box of the pixels showing `object` (-1: any object).
PixelBox referenceBox(const PixelHits& hits, const PinholeIntrinsics& k, int object = -1);

struct CropWindow {
  int left = 0, top = 0, side = 0;  // square [left, left + side) x [top, top + side) of the canvas
};
// extract_square_patch: the box (x + dx, y + dy) truncated to integers, side int(max(w, h) * pad),
// centred on the shifted box centre.
CropWindow cropWindow(const PixelBox& box, double padFactor, double dx = 0, double dy = 0);

struct PhongLight {
  Vec3d positionCam{400, -400, -400};  // mm, OpenCV camera frame
  double ambient = 0.4, diffuse = 0.8, specular = 0.3;
};

// AAE's Phong-like shading (its depth_shader_phong.frag) of a surface point p (camera frame, mm)
// with normal n: (ambient + diffuse n.l + specular r.v) times the colour, r.v without an
// exponent; not clamped (the caller clamps each channel to 1, as the shader does).
Vec3d phongShade(const PhongLight& light, const Vec3d& color, const Vec3d& p, Vec3d n);

struct CropShading {
  Vec3d color{223 / 255.0, 214 / 255.0, 205 / 255.0};  // Phong: the objects' colour
  PhongLight light;
  bool pathTraced = false;  // path tracer with `material` and a point light at light.positionCam
  Material material;
  PathTracerSettings pathTracer;
};

struct CropPixels {
  std::vector<uint8_t> bgr;     // S x S x 3
  std::vector<float> depth;     // S x S mm (0 = background), when asked for
  std::vector<uint8_t> object;  // S x S: index of the object shown, 255 = background
};

CropPixels renderCrop(const EmbreeScene& es, const std::vector<PlacedObject>& objects, const PixelHits& hits, const CropWindow& window,
                      int cropSize, const PinholeIntrinsics& k, const CropShading& shading, bool depth);

}  // namespace binsynth
