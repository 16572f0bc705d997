#pragma once
// Exact ground truth from one ray per pixel centre (no anti-aliasing):
//  - depth: z along the optical axis in mm (0 where the ray hits nothing);
//  - visible instance id: the first surface the pixel-centre ray hits (-1 = none);
//  - camera-space unit normals (facing the camera);
//  - amodal (full) silhouette of every annotated instance as if nothing occluded it, on the
//    3x canvas of the BOP toolkit (pixels x in [-W, 2W), y in [-H, 2H)), so that truncated
//    instances get their off-image pixel counts.
#include <cstdint>
#include <vector>

#include "render/embree_scene.h"

namespace binsynth {

// Amodal silhouette of one instance inside a rectangle of the 3x canvas. Pixel (x, y) is in
// image coordinates; the rectangle may extend past the image on every side.
struct AmodalMask {
  int x0 = 0, y0 = 0, w = 0, h = 0;
  std::vector<uint8_t> covered;  // w * h, row-major, 0/1
  // With GroundTruthOptions::amodalDepth: z (mm) of the instance rendered alone at covered
  // pixels inside the image (w * h, 0 elsewhere), what the BOP toolkit's bop19 rule compares.
  std::vector<float> depth;
  int64_t pxCountAll = 0;        // covered pixels on the whole 3x canvas
  int64_t pxCountInImage = 0;    // covered pixels inside the image
  int64_t raysTraced = 0;        // rays the amodal pass cast for it
  bool at(int x, int y) const {
    const int lx = x - x0, ly = y - y0;
    return lx >= 0 && ly >= 0 && lx < w && ly < h && covered[static_cast<size_t>(ly) * w + lx];
  }
};

struct GroundTruth {
  int width = 0, height = 0;
  std::vector<float> depth;        // mm
  std::vector<int32_t> instance;   // visible instance index or -1
  std::vector<int16_t> part;       // model part hit (material lookup), -1 = none
  std::vector<Vec3f> normal;       // camera space, zero where nothing was hit
  std::vector<Vec2f> rayXY;        // with a lens distortion only: each pixel's ray (x, y, 1) in the camera frame (else empty: K^-1 [u, v, 1])
  std::vector<AmodalMask> amodal;  // per scene instance; empty mask for non-annotated ones
  int64_t amodalRays = 0;          // rays the amodal pass traced (for the benchmark)
  size_t index(int x, int y) const { return static_cast<size_t>(y) * width + x; }
  // The camera-frame ray of pixel (x, y), scaled to z = 1 (without Newton's method under a lens).
  Vec3d camRay(const PinholeIntrinsics& k, int x, int y) const {
    if (rayXY.empty()) return k.camRayThrough(x, y);
    const Vec2f& r = rayXY[index(x, y)];
    return {r.x(), r.y(), 1.0};
  }
};

struct GroundTruthOptions {
  bool amodal = true;        // amodal masks of the instances marked `annotated`
  // Take each instance's visible pixels as covered instead of tracing them again: faster, and
  // amodal >= visible holds exactly even where two passes' float rounding could disagree on a
  // silhouette edge. Off traces every pixel (tests use it to check the two passes agree).
  bool unionVisible = true;
  // Also record each instance's own depth inside the image (closest hits instead of occlusion
  // tests): needed for the BOP toolkit's depth-tolerance visibility (bop19 masks).
  bool amodalDepth = false;
};

// The primary pass alone (depth, visible ids, parts, normals): 4x4 ray packets, tiles in parallel.
void tracePrimary(const EmbreeScene& es, GroundTruth& gt);
// Amodal masks of the annotated instances: each instance's own BVH, traced only inside the
// convex hull of its projected box (clipped to the 3x canvas). Needs tracePrimary first.
void traceAmodal(const EmbreeScene& es, const GroundTruthOptions& options, GroundTruth& gt);

GroundTruth renderGroundTruth(const EmbreeScene& es, const GroundTruthOptions& options = {});

}  // namespace binsynth
