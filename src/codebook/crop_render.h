#pragma once
// The building blocks of AAE-style crops (docs/codebook.md, "Crops: the reference conventions"),
// shared by codebooks and AAE training pairs:
//   traceObjects  (render/object_trace.h) which object each pixel of the full render shows;
//   referenceBox  AAE's calc_2d_bbox of one object's pixels (grown by 1 px, clipped);
//   cropWindow    AAE's extract_square_patch window, optionally shifted (training offsets),
//                 clipped to the canvas as the reference does (or kept square and padded);
//   renderCrop    the S x S nearest-neighbour crop (cv2.INTER_NEAREST's source pixels),
//                 shaded by AAE's renderer (MODEL reconst or cad) or path-traced, BGR.
#include <array>
#include <cstdint>
#include <vector>

#include "assets/appearance.h"
#include "assets/material.h"
#include "render/embree_scene.h"
#include "render/object_trace.h"
#include "render/path_tracer.h"
#include "scene/camera.h"

namespace binsynth {

struct PixelBox {
  int x = 0, y = 0, w = 0, h = 0;
  bool empty = true;
};
// The box of the pixels showing `object` (-1: any object).
PixelBox referenceBox(const PixelHits& hits, const PinholeIntrinsics& k, int object = -1);

// What happens where the square leaves the canvas: Clip (AAE's extract_square_patch: the window
// is cut to the canvas and the rest stretched to S x S by the resize) or Pad (the square is kept,
// black outside the canvas, as AAE's test-time crop does).
enum class CropBorder { Clip, Pad };

struct CropWindow {
  int left = 0, top = 0, right = 0, bottom = 0;  // [left, right) x [top, bottom) of the canvas (Pad: may leave it)
  bool empty() const { return right <= left || bottom <= top; }
  int width() const { return right - left; }
  int height() const { return bottom - top; }
};
// extract_square_patch: the box (x + dx, y + dy) truncated to integers, side int(max(w, h) * pad),
// centred on the shifted box centre; Clip: left = int(max(cx - side/2, 0)),
// right = int(min(cx + side/2, W)) (likewise top, bottom), as the reference.
CropWindow cropWindow(const PixelBox& box, double padFactor, const PinholeIntrinsics& k, CropBorder border, double dx = 0, double dy = 0);

struct PhongLight {
  // mm, OpenCV camera frame. AAE's renderer (gl_utils/camera.py realCamera) flips only z, so its
  // eye coordinates are OpenCV's (x, y, -z): its light (400, 400, 400) is (400, 400, -400) here.
  Vec3d positionCam{400, 400, -400};
  double ambient = 0.4, diffuse = 0.8, specular = 0.3;
};

// The reference fragment shader (depth_shader_phong.frag and cad_shader.frag): with unit normal
// N, unit light direction L and unit view direction V, (ambient + diffuse max(N.L, 0)
// + specular max(reflect(-L, N).V, 0)) times the colour, without an exponent or a back-face
// flip; not clamped (the caller clamps each channel to 1, as the shader does).
Vec3d phongFragment(const PhongLight& light, const Vec3d& color, const Vec3d& N, const Vec3d& L, const Vec3d& V);

// The naive set's shading of a surface point p (camera frame, mm) with normal n (turned to the
// camera): phongFragment with L and V from p.
Vec3d phongShade(const PhongLight& light, const Vec3d& color, const Vec3d& p, Vec3d n);

// AAE's two renderers (the experiment's MODEL): Reconst (meshrenderer_phong: the PLY's vertex
// colours, or 160/255 grey without them; the file's vertex normals, interpolated as its vertex
// shader leaves them; the light direction normalised per vertex and interpolated; ambient not
// jittered in training) or Cad (meshrenderer: one colour, 223/214/205; flat face normals; the
// light direction per pixel; ambient jittered like diffuse and specular).
enum class AaeModel { Reconst, Cad };

struct CropShading {
  AaeModel model = AaeModel::Reconst;
  Vec3d color{160 / 255.0, 160 / 255.0, 160 / 255.0};  // Reconst: where a mesh has no vertex colours; Cad: every pixel
  PhongLight light;
  bool pathTraced = false;  // path tracer with `material` and a point light at light.positionCam
  Material material;        // with the model's own vertex colours and textures over it (Use), or alone
  FileAppearance fileAppearance = FileAppearance::Use;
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
