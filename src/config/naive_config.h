#pragma once
// YAML -> the "naive" detector-set job (docs/naive.md lists every key).
#include "assets/appearance.h"
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "assets/material.h"
#include "assets/model_loader.h"
#include "codebook/crop_render.h"
#include "dataset/visibility.h"
#include "image/augment.h"
#include "render/path_tracer.h"
#include "scene/camera.h"

namespace binsynth {

struct NaiveObject {
  std::string name;
  int objId = 1;
  std::shared_ptr<const Model> model;
  Vec3d color{223 / 255.0, 214 / 255.0, 205 / 255.0};  // Phong colour (0-1)
  Material material;                                   // path tracer
  // file_colors: use (the model's vertex colours and textures: the Phong colour per pixel, the
  // path tracer's materials per part; `color` then only carries the jitter) | ignore
  FileAppearance appearance = FileAppearance::Use;
  bool ownLook() const { return appearance == FileAppearance::Use && hasFileAppearance(*model); }
};

struct NaiveConfig {
  std::string name = "naive";
  std::vector<NaiveObject> objects;
  int images = 1000, imagesPerChunk = 100;  // a chunk is one BOP scene folder of train_naive/
  PinholeIntrinsics k{640, 480, 560, 560, 320, 240, {}};  // the reference: f = (W + H) / 2, centred
  int minInstances = 5, maxInstances = 19;  // inclusive: the reference's np.random.randint(5, 20)
  double distanceMin = 1600.0 / 3, distanceMode = 800, distanceMax = 3200.0 / 3;  // triangular (mm)
  double positionFraction = 0.35;  // |tx| <= f tz W / fx (and likewise y)
  double colorJitter = 0;          // Phong colour * U(1 - j, 1 + j) per instance and channel
  // Light of each image (Phong): position uniform in the box (mm, OpenCV camera frame), weights
  // jittered by +-0.1 as the reference's render_many.
  PhongLight light;
  // The reference draws 1000 U[0,1]^3 in its eye coordinates, OpenCV's (x, y, -z).
  Vec3d lightMin{0, 0, -1000}, lightMax{1000, 1000, 0};
  double lightJitter = 0.1;
  bool pathTraced = false;
  PathTracerSettings pathTracer;
  std::filesystem::path backgroundFolder;  // empty: procedural textures
  double backgroundMinScale = 0.5;         // crop side as a fraction of the largest fitting one
  double cropProbability = 0, cropMax = 0.1;  // random crop (each side up to cropMax), resized back
  std::vector<AugmentParams> augment;
  std::string rgbFormat = "jpg";
  int jpegQuality = 95;
  double depthScale = 0.1;
  VisibilityRule visibility;
  uint64_t seed = 1;
  nlohmann::json configJson;  // the file as written, for the job record
};

// Two instances of an image are never in directions with a cosine above this (the reference's).
constexpr double kNaiveMaxDirectionCos = 0.99;

// Whether maxInstances directions, pairwise further apart than acos(kNaiveMaxDirectionCos), fit
// in the position window when drawn one by one with redraws (see naive_config.cpp).
bool naiveDirectionsFit(const NaiveConfig& c);

NaiveConfig parseNaiveConfig(const std::string& file, const std::vector<std::filesystem::path>& materialDirs);

}  // namespace binsynth
