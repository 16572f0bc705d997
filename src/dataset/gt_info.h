#pragma once
// Per-instance mask statistics with the BOP toolkit's conventions (written in
// docs/dataset.md under "Layout"): px_count_all on the 3x canvas, bbox_obj not clipped, w = xmax - xmin, both boxes
// [-1, -1, -1, -1] when nothing is visible, visib_fract = px_count_visib / px_count_all.
#include <array>
#include <cstdint>

#include "image/image.h"
#include "dataset/visibility.h"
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

// Statistics of every instance from its amodal mask and its visible mask (either rule).
std::vector<InstanceGtInfo> computeAllGtInfo(const GroundTruth& gt, const std::vector<VisibleMask>& visible);
// Exact rule: computeAllGtInfo(gt, exactVisibleMasks(gt)).
std::vector<InstanceGtInfo> computeAllGtInfo(const GroundTruth& gt);
// One instance, exact rule, by a plain scan of the whole image (the reference the tests use).
InstanceGtInfo computeGtInfo(const GroundTruth& gt, int instance);

// 0/255 masks, image-sized: amodal (clipped to the image), visible (either rule), and the
// exact visible mask by a plain scan of the ids.
ImageU8 amodalMaskImage(const GroundTruth& gt, int instance);
ImageU8 visibleMaskImage(const VisibleMask& mask, int width, int height);
ImageU8 visibleMaskImage(const GroundTruth& gt, int instance);

}  // namespace binsynth
