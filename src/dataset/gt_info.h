#pragma once
// Per-instance mask statistics with the BOP toolkit's conventions (shared/docs/bop-format.md
// section 7): px_count_all on the 3x canvas, bbox_obj not clipped, w = xmax - xmin, both boxes
// [-1, -1, -1, -1] when nothing is visible, visib_fract = px_count_visib / px_count_all.
#include <array>
#include <cstdint>

#include "image/image.h"
#include "render/ground_truth.h"

namespace binsynth {

struct BopBox {
  int x = -1, y = -1, w = -1, h = -1;
  std::array<int, 4> array() const { return {x, y, w, h}; }
};

struct InstanceGtInfo {
  BopBox bboxObj, bboxVisib;
  int64_t pxCountAll = 0, pxCountValid = 0, pxCountVisib = 0;
  double visibFract = 0;
};

// Exact visibility: a pixel is visible for the instance its pixel-centre ray hits first.
InstanceGtInfo computeGtInfo(const GroundTruth& gt, int instance);
// The same for every instance with one pass over the visible ids (not one per instance).
std::vector<InstanceGtInfo> computeAllGtInfo(const GroundTruth& gt);

// 0/255 masks of one instance, image-sized: amodal (clipped to the image) and visible.
ImageU8 amodalMaskImage(const GroundTruth& gt, int instance);
ImageU8 visibleMaskImage(const GroundTruth& gt, int instance);
// Faster when the instance's visible box is known (info from computeAllGtInfo).
ImageU8 visibleMaskImage(const GroundTruth& gt, int instance, const InstanceGtInfo& info);

}  // namespace binsynth
