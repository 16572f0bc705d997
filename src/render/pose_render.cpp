#include "render/pose_render.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>

#include "render/object_trace.h"

namespace binsynth {

PoseRenderer::PoseRenderer(std::shared_ptr<const Model> model) : model_(std::move(model)) {
  scene_.models.push_back(model_);
  scene_.addInstance("model", 0, Rigid3d::Identity(), scene_.addMaterial(Material{}));
  bvh_ = std::make_unique<EmbreeScene>(device_, scene_);  // watertight, as the dataset's depth
}

void PoseRenderer::renderDepths(const std::vector<Rigid3d>& poses, const PinholeIntrinsics& k, float* out) const {
  const size_t image = static_cast<size_t>(k.width) * k.height;
  tbb::parallel_for(size_t(0), poses.size(), [&](size_t i) {
    setTracingFloatMode();
    float* d = out + i * image;
    std::fill(d, d + image, 0.0f);
    const PixelHits h = traceObjects(*bvh_, {{0, poses[i]}}, k);
    for (int ly = 0; ly < h.h; ++ly)
      std::memcpy(d + static_cast<size_t>(h.y0 + ly) * k.width + h.x0, h.t.data() + static_cast<size_t>(ly) * h.w, sizeof(float) * h.w);
  });
}

std::vector<ImageF> PoseRenderer::renderDepths(const std::vector<Rigid3d>& poses, const PinholeIntrinsics& k) const {
  std::vector<float> all(poses.size() * k.width * k.height);
  renderDepths(poses, k, all.data());
  std::vector<ImageF> images;
  for (size_t i = 0; i < poses.size(); ++i) {
    ImageF im(k.width, k.height, 1);
    std::copy_n(all.data() + i * im.pixels.size(), im.pixels.size(), im.pixels.begin());
    images.push_back(std::move(im));
  }
  return images;
}

std::vector<PoseScore> PoseRenderer::score(const float* observed, const uint8_t* mask, const std::vector<Rigid3d>& poses, const PinholeIntrinsics& k,
                                           double margin, int64_t* rays) const {
  std::vector<PoseScore> scores(poses.size());
  std::atomic<int64_t> traced{0};
  tbb::parallel_for(size_t(0), poses.size(), [&](size_t i) {
    setTracingFloatMode();
    int64_t count = 0;
    const PixelHits h = traceObjects(*bvh_, {{0, poses[i]}}, k, &count);
    traced += count;
    PoseScore& s = scores[i];
    for (int ly = 0; ly < h.h; ++ly)
      for (int lx = 0; lx < h.w; ++lx) {
        const float rendered = h.t[static_cast<size_t>(ly) * h.w + lx];
        if (!(rendered > 0)) continue;  // A3
        ++s.silhouette;
        const size_t p = static_cast<size_t>(h.y0 + ly) * k.width + (h.x0 + lx);
        if (!mask[p]) continue;  // A1
        const double err = std::abs(double(observed[p]) - double(rendered));
        if (!(err < margin)) continue;  // A2
        s.e += err;
        ++s.n;
      }
    s.mean = s.n > 0 ? s.e / s.n : std::numeric_limits<double>::infinity();
    s.overlap = s.silhouette > 0 ? double(s.n) / s.silhouette : 0.0;
  });
  if (rays) *rays += traced;
  return scores;
}

}  // namespace binsynth

namespace binsynth {

std::string rigidPoseProblem(const Mat3d& r, const Vec3d& t) {
  if (!r.allFinite()) return "R has a non-finite entry";
  if (!t.allFinite()) return "t has a non-finite entry";
  const double off = (r.transpose() * r - Mat3d::Identity()).cwiseAbs().maxCoeff();
  if (!(off <= 1e-3)) return "R is not a rotation (R^T R differs from I by " + std::to_string(off) + ")";
  if (r.determinant() < 0) return "R is a reflection (det < 0), not a rotation";
  return "";
}

std::string intrinsicsProblem(const PinholeIntrinsics& k) {
  if (k.width < 1 || k.height < 1 || k.width > 16384 || k.height > 16384)
    return "image size " + std::to_string(k.width) + " x " + std::to_string(k.height) + " is outside [1, 16384]";
  if (!(std::isfinite(k.fx) && std::isfinite(k.fy) && k.fx > 0 && k.fy > 0)) return "fx and fy must be finite and > 0";
  if (!(std::isfinite(k.cx) && std::isfinite(k.cy))) return "cx and cy must be finite";
  return "";
}

}  // namespace binsynth
