#include "dataset/view_labels.h"

#include <algorithm>

namespace binsynth {

namespace {

// Amodal in-image box with COCO's +1 convention; {-1} when the mask is empty.
std::array<int, 4> cocoBox(const AmodalMask& m, int width, int height) {
  int x0 = width, y0 = height, x1 = -1, y1 = -1;
  for (int y = std::max(0, m.y0); y < std::min(height, m.y0 + m.h); ++y)
    for (int x = std::max(0, m.x0); x < std::min(width, m.x0 + m.w); ++x)
      if (m.covered[static_cast<size_t>(y - m.y0) * m.w + (x - m.x0)]) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  if (x1 < 0) return {-1, -1, -1, -1};
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

}  // namespace

ViewLabels deriveLabels(const Scene& scene, const PinholeCamera& camera, const GroundTruth& gt, double depthScale, const VisibilityRule& rule) {
  ViewLabels labels;
  labels.visible = visibleMasks(gt, camera.intrinsics, depthScale, rule);
  const std::vector<InstanceGtInfo> infos = computeAllGtInfo(gt, labels.visible);
  const Rigid3d camFromWorld = camera.camFromWorld();
  for (size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& instance = scene.instances[i];
    if (!instance.annotated) continue;
    InstanceLabel l;
    l.instance = static_cast<int>(i);
    l.objId = instance.objId;
    l.camFromModel = camFromWorld * instance.worldFromModel;
    l.info = infos[i];
    l.cocoBox = cocoBox(gt.amodal[i], gt.width, gt.height);
    labels.annotated.push_back(l);
  }
  return labels;
}

}  // namespace binsynth
