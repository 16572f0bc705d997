#pragma once
// Codebook crops with the reference conventions (docs/codebook.md, "Crops"): object at
// t = (0, 0, distance) with rotation R (camFromModel), mask = depth > 0, tight box grown by 1 px
// and clipped, square crop of side int(max(w, h) * pad) centred on the box (padded with black
// where it leaves the image), nearest-neighbour resize to S x S, BGR.
//
// Fast path: only pixels inside the convex hull of the projected model box are traced, against
// the model's own BVH in its own frame, and only once each; the crop then reads those pixels.
// This gives the same bytes as rendering the full image first (renderCodebookEntryNaive).
// Built from codebook/crop_render.h, which AAE training pairs share.
#include <array>
#include <cstdint>
#include <vector>

#include "codebook/crop_render.h"
#include "render/embree_scene.h"
#include "render/path_tracer.h"
#include "scene/camera.h"

namespace binsynth {

struct CodebookRenderSettings {
  PinholeIntrinsics k{720, 540, 1075.65, 1073.90, 360, 270, {}};
  double distance = 700;         // mm
  int cropSize = 128;
  double padFactor = 1.2;
  Vec3d color{223 / 255.0, 214 / 255.0, 205 / 255.0};  // AAE's `cad` colour
  // AAE's light at (400, 400, 400) in OpenGL eye coordinates = (400, -400, -400) in OpenCV's.
  Vec3d lightCam{400, -400, -400};
  double ambient = 0.4, diffuse = 0.8, specular = 0.3;
  bool pathTraced = false;       // path tracer with `material` instead of the Phong-like shading
  Material material;
  PathTracerSettings pathTracer;
  bool depth = false;            // also keep the crop's depth (mm, float)
};

struct CodebookEntry {
  std::array<int32_t, 4> box{0, 0, 0, 0};  // x, y, w, h in the full render (AAE calc_2d_bbox)
  std::vector<uint8_t> bgr;                // S x S x 3
  std::vector<float> depth;                // S x S, when requested
  bool empty = true;                       // the object is not visible at all
};

// The reference shading of codebook entries and training targets (the fixed light).
CropShading referenceShading(const CodebookRenderSettings& s);

// `es` holds the model as scene model 0 (any instances are ignored).
CodebookEntry renderCodebookEntry(const EmbreeScene& es, const Mat3d& camFromModel, const CodebookRenderSettings& s, int64_t* rays = nullptr);
// Reference implementation: the whole K-sized image first, then the same box and crop.
CodebookEntry renderCodebookEntryNaive(const EmbreeScene& es, const Mat3d& camFromModel, const CodebookRenderSettings& s);

}  // namespace binsynth
