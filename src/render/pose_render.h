#pragma once
// Pose hypotheses of one model: depth images of the model alone at N poses, and the depth-error
// score of each against an observed depth image (the study's pose filter, eq. 5.2):
//   e_i = sum over (p, q) in A^i of |Omega(p, q) - Omega_bar_i(p, q)|,
//   A^i = A1 & A2 & A3: A1 the predicted mask, A2 the pixels where |Omega - Omega_bar_i| < m,
//   A3 the rendered silhouette (Omega_bar_i > 0),
// with Omega the observed depth and Omega_bar_i the rendered one (mm). One BVH for the model,
// built once; each pose is traced only inside its projected box (render/object_trace.h), poses
// in parallel. Rays through integer pixel centres, as the dataset's ground truth.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "assets/triangle_mesh.h"
#include "image/image.h"
#include "render/embree_scene.h"
#include "scene/camera.h"

namespace binsynth {

struct PoseScore {
  double e = 0;         // the sum above, mm
  int64_t n = 0;        // |A^i|
  double mean = 0;      // e / n (infinity when n = 0)
  double overlap = 0;   // |A^i| / |A3| (0 when the pose shows nothing)
  int64_t silhouette = 0;  // |A3|
};

class PoseRenderer {
 public:
  explicit PoseRenderer(std::shared_ptr<const Model> model);
  const Model& model() const { return *model_; }

  // N depth images (mm, 0 where the model is not hit), written to out[N * H * W] (row-major).
  void renderDepths(const std::vector<Rigid3d>& camFromModel, const PinholeIntrinsics& k, float* out) const;
  std::vector<ImageF> renderDepths(const std::vector<Rigid3d>& camFromModel, const PinholeIntrinsics& k) const;

  // observedMm and predictedMask are W x H of k (mask: nonzero = in A1).
  std::vector<PoseScore> score(const float* observedMm, const uint8_t* predictedMask, const std::vector<Rigid3d>& camFromModel,
                               const PinholeIntrinsics& k, double marginMm, int64_t* rays = nullptr) const;

 private:
  std::shared_ptr<const Model> model_;
  Scene scene_;
  EmbreeDevice device_;
  std::unique_ptr<EmbreeScene> bvh_;
};

}  // namespace binsynth

namespace binsynth {
// Why (R, t) is not a camera-from-model pose: a non-finite entry, R not orthonormal within
// 1e-3 (max |R^T R - I|) or a reflection (det < 0), t not finite; empty when it is one.
std::string rigidPoseProblem(const Mat3d& r, const Vec3d& t);
// Why K is not usable for pose rendering: sizes outside [1, 16384], focal lengths not positive
// and finite, principal point not finite; empty when it is fine.
std::string intrinsicsProblem(const PinholeIntrinsics& k);
}  // namespace binsynth
