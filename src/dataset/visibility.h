#pragma once
// Visible masks (mask_visib) under the two rules written in docs/dataset.md ("Visible masks"):
//  - exact: a pixel is visible for the instance its pixel-centre ray hits first; the masks
//    partition the image (no overlaps between touching parts, no seams);
//  - bop19: the BOP toolkit's rule on distance images, dist_gt - dist_im <= delta or no scene
//    depth, with the scene depth as written (quantised by depth_scale); touching parts overlap
//    within delta, exactly as a re-run of bop_toolkit's calc_gt_masks.py gives.
#include <cstdint>
#include <string>
#include <vector>

#include "render/ground_truth.h"
#include "scene/camera.h"

namespace binsynth {

enum class VisibleMaskMode { Exact, Bop19 };

struct VisibilityRule {
  VisibleMaskMode mode = VisibleMaskMode::Exact;
  double deltaMm = 5;  // bop19 only: the BOP 2020 PBR training images' tolerance
};

const char* visibleMaskModeName(VisibleMaskMode mode);
std::string visibleMaskRuleText(const VisibilityRule& rule);  // recorded in the dataset

// One instance's visible pixels inside the image, within the rectangle that holds them.
struct VisibleMask {
  int x0 = 0, y0 = 0, w = 0, h = 0;
  std::vector<uint8_t> covered;  // w * h, 0/1
  int64_t count = 0;
  bool at(int x, int y) const {
    const int lx = x - x0, ly = y - y0;
    return lx >= 0 && ly >= 0 && lx < w && ly < h && covered[static_cast<size_t>(ly) * w + lx];
  }
};

// Exact rule, every instance in one pass over the visible ids.
std::vector<VisibleMask> exactVisibleMasks(const GroundTruth& gt);
// bop19 rule for the annotated instances (needs GroundTruthOptions::amodalDepth).
std::vector<VisibleMask> bop19VisibleMasks(const GroundTruth& gt, const PinholeIntrinsics& k, double depthScale, double deltaMm);
std::vector<VisibleMask> visibleMasks(const GroundTruth& gt, const PinholeIntrinsics& k, double depthScale, const VisibilityRule& rule);

}  // namespace binsynth
