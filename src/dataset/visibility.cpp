#include "dataset/visibility.h"

#include "dataset/encode.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace binsynth {

const char* visibleMaskModeName(VisibleMaskMode mode) { return mode == VisibleMaskMode::Bop19 ? "bop19" : "exact"; }

std::string visibleMaskRuleText(const VisibilityRule& rule) {
  if (rule.mode == VisibleMaskMode::Exact)
    return "a pixel is visible for the instance its pixel-centre ray hits first (masks partition the image)";
  return fmt::format(
      "bop_toolkit bop19: visible where the instance rendered alone covers the pixel and dist_gt - dist_im <= {} mm or dist_im == 0 "
      "(distances from z with integer pixel coordinates; dist_im from the written depth)",
      rule.deltaMm);
}

std::vector<VisibleMask> exactVisibleMasks(const GroundTruth& gt) {
  const size_t n = gt.amodal.size();
  std::vector<int> xmin(n, std::numeric_limits<int>::max()), ymin(n, std::numeric_limits<int>::max()), xmax(n, -1), ymax(n, -1);
  for (int y = 0; y < gt.height; ++y)
    for (int x = 0; x < gt.width; ++x) {
      const int id = gt.instance[gt.index(x, y)];
      if (id < 0 || static_cast<size_t>(id) >= n) continue;
      xmin[id] = std::min(xmin[id], x), xmax[id] = std::max(xmax[id], x);
      ymin[id] = std::min(ymin[id], y), ymax[id] = std::max(ymax[id], y);
    }
  std::vector<VisibleMask> masks(n);
  for (size_t i = 0; i < n; ++i) {
    if (xmax[i] < 0) continue;
    VisibleMask& m = masks[i];
    m.x0 = xmin[i], m.y0 = ymin[i], m.w = xmax[i] - xmin[i] + 1, m.h = ymax[i] - ymin[i] + 1;
    m.covered.assign(static_cast<size_t>(m.w) * m.h, 0);
    for (int y = m.y0; y < m.y0 + m.h; ++y)
      for (int x = m.x0; x < m.x0 + m.w; ++x)
        if (gt.instance[gt.index(x, y)] == static_cast<int>(i)) {
          m.covered[static_cast<size_t>(y - m.y0) * m.w + (x - m.x0)] = 1;
          ++m.count;
        }
  }
  return masks;
}

std::vector<VisibleMask> bop19VisibleMasks(const GroundTruth& gt, const PinholeIntrinsics& k, double depthScale, double deltaMm) {
  std::vector<VisibleMask> masks(gt.amodal.size());
  for (size_t i = 0; i < gt.amodal.size(); ++i) {
    const AmodalMask& a = gt.amodal[i];
    if (a.covered.empty()) continue;
    if (a.depth.size() != a.covered.size())
      throw std::logic_error("bop19 visible masks need the amodal pass with per-instance depth (GroundTruthOptions::amodalDepth)");
    // The amodal rectangle clipped to the image.
    const int xs = std::max(0, a.x0), ys = std::max(0, a.y0), xe = std::min(gt.width, a.x0 + a.w), ye = std::min(gt.height, a.y0 + a.h);
    if (xs >= xe || ys >= ye) continue;
    VisibleMask& m = masks[i];
    m.x0 = xs, m.y0 = ys, m.w = xe - xs, m.h = ye - ys;
    m.covered.assign(static_cast<size_t>(m.w) * m.h, 0);
    for (int y = ys; y < ye; ++y)
      for (int x = xs; x < xe; ++x) {
        const size_t ai = static_cast<size_t>(y - a.y0) * a.w + (x - a.x0);
        if (!a.covered[ai] || !(a.depth[ai] > 0)) continue;
        // misc.depth_im_to_dist_im_fast: the same factor for both images at a pixel (the length
        // of the pixel's ray per unit of depth; with a lens distortion, of the bent ray).
        const Vec3d ray = gt.camRay(k, x, y);
        const double f = std::sqrt(1 + ray.x() * ray.x() + ray.y() * ray.y());
        const double zScene = encodeDepthValue(gt.depth[gt.index(x, y)], depthScale) * depthScale;  // as written
        const double distGt = a.depth[ai] * f, distIm = zScene * f;
        if (distIm == 0 || distGt - distIm <= deltaMm) {
          m.covered[static_cast<size_t>(y - ys) * m.w + (x - xs)] = 1;
          ++m.count;
        }
      }
  }
  return masks;
}

std::vector<VisibleMask> visibleMasks(const GroundTruth& gt, const PinholeIntrinsics& k, double depthScale, const VisibilityRule& rule) {
  return rule.mode == VisibleMaskMode::Bop19 ? bop19VisibleMasks(gt, k, depthScale, rule.deltaMm) : exactVisibleMasks(gt);
}

}  // namespace binsynth
