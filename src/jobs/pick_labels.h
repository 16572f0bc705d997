#pragma once
// Pick labels of a settled pile (docs/pick.md), from the posed render meshes:
//  - the support graph: part A rests on B when a point of A lies within contact_mm of B's surface
//    where B's outward normal is within the friction cone (atan(friction)) of straight up; free =
//    nothing rests on it; layer = 0 for free parts, else 1 + the largest layer of the parts on it
//    (parts resting on each other in a cycle share a layer: core/graph_layers.h);
//  - parallel-jaw grasps per part (world frame, scene-wide): antipodal surface pairs within the
//    friction cone, the opening within the gripper's range, approached from above within a cone,
//    both fingers and the palm free of every surface of the scene (pile, bin, floor);
//  - suction points per part and view: visible pixels of the part, its surface point and normal
//    there, the seal from the cup rim's departure from the tangent plane (0 where the rim leaves
//    the part or meets another), kept only where the approach along the normal is free.
// Every draw is a fixed stride: the labels depend on nothing but the scene and the view.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/pick_config.h"
#include "dataset/view_labels.h"
#include "physics/bin_spec.h"
#include "physics/part_surface.h"
#include "render/embree_scene.h"
#include "render/ground_truth.h"
#include "scene/scene.h"

namespace binsynth {

struct Grasp {
  Vec3d center;                    // between the jaws, world mm
  Mat3d R = Mat3d::Identity();     // columns: closing axis x, y = z cross x, approach z (towards the part)
  double width = 0;                // jaw opening at contact, mm
  double score = 0;                // in (0, 1]: the contacts' and the approach's margins to their cones
};

struct PartPick {
  std::vector<int> restsOn;        // scene instance indices of the parts (and distractors) below it
  bool onBin = false, onFloor = false;
  bool free = true;
  int layer = 0;
  std::vector<Grasp> grasps;       // best first
};

// What the scene's surfaces are: a render surface per instance (null: the bin and the floor,
// which are `bin`'s boxes and the plane z = -bin.wall).
struct PickScene {
  const Scene* scene = nullptr;
  std::vector<std::shared_ptr<const PartSurface>> surfaces;  // per scene instance
  BinSpec bin;
  const EmbreeScene* bvh = nullptr;                          // the scene's (world frame)
};

// Per scene instance (bin and floor entries stay empty).
std::vector<PartPick> pickScene(const PickScene& s, const PickConfig& c);

struct SuctionPoint {
  Vec3d point, normal;  // camera frame, mm; normal outward
  double seal = 0;
};

// The seal of a suction cup on instance `inst` at world point p with outward normal n: 1 - the
// rim's largest departure from the tangent plane / max_deviation_mm (16 rim points dropped onto
// the surface along -n), 0 where a rim point lands off the part (an edge, another part) or the
// way in along n (from the centre and every rim point, approach_mm long) meets anything.
double suctionSeal(const PickScene& s, int inst, const Vec3d& p, const Vec3d& n, const PickConfig& c);

// Per annotated instance of the view (labels.annotated order), best first.
std::vector<std::vector<SuctionPoint>> pickSuction(const PickScene& s, const PinholeCamera& camera, const GroundTruth& gt, const ViewLabels& labels,
                                                   const PickConfig& c);

// One image's scene_pick entry: a list aligned with scene_gt (`rests_on` as gt indices, or "bin",
// "floor", "distractor"), points and frames in the camera frame.
nlohmann::json pickImageJson(const std::vector<PartPick>& parts, const std::vector<std::vector<SuctionPoint>>& suction, const ViewLabels& labels,
                             const Scene& scene, const PinholeCamera& camera);

}  // namespace binsynth
