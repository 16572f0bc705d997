#pragma once
// The labels of one view, derived from its ground truth and nothing else: visible masks under
// the dataset's rule, the BOP statistics (scene_gt_info), each annotated instance's pose in the
// camera (scene_gt) and its COCO box. The BOP writer writes them; the Python API returns them.
#include <array>
#include <vector>

#include "dataset/gt_info.h"
#include "dataset/visibility.h"
#include "render/ground_truth.h"
#include "scene/scene.h"

namespace binsynth {

// One annotated instance, in scene_gt order.
struct InstanceLabel {
  int instance = 0;  // index into Scene::instances (and GroundTruth::amodal, ViewLabels::visible)
  int objId = 0;
  Rigid3d camFromModel = Rigid3d::Identity();
  InstanceGtInfo info;
  std::array<int, 4> cocoBox{-1, -1, -1, -1};  // amodal box inside the image, COCO's +1 widths; -1s when empty
};

struct ViewLabels {
  std::vector<VisibleMask> visible;     // per scene instance
  std::vector<InstanceLabel> annotated;  // the annotated instances, in scene order (visible or not)
};

// `gt` was traced from `camera` and needs amodal masks (with amodal depth for the bop19 rule).
ViewLabels deriveLabels(const Scene& scene, const PinholeCamera& camera, const GroundTruth& gt, double depthScale, const VisibilityRule& rule);

}  // namespace binsynth
