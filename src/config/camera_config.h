#pragma once
// YAML -> camera. Keys (see docs/scene-format.md):
//   resolution: [W, H]
//   intrinsics: {fx, fy, cx, cy}   or   fov_deg: horizontal field of view (cx, cy at the centre)
//   pose: {look_at: {eye, target, up}}  or  {cam_R_w2c: [9 row-major], cam_t_w2c: [3 mm]}
//   distortion: [k1, k2, p1, p2, k3] or 8 numbers (OpenCV's order, k4..k6 rational), or a
//               mapping {k1: .., p1: .., ...}; optional (docs/sensors.md)
#include <string>

#include "config/yaml_node.h"
#include "scene/camera.h"

namespace binsynth {

PinholeIntrinsics parseIntrinsics(const YamlNode& camera);
Rigid3d parseWorldFromCam(const YamlNode& pose);
PinholeCamera parseCamera(const YamlNode& camera);

// A lens distortion for intrinsics `k`; fails when the model folds over inside the image.
LensDistortion parseDistortion(const YamlNode& node, const PinholeIntrinsics& k);

// Known sensors' nominal intrinsics, for `camera: {preset: NAME}` (false: no such preset).
bool intrinsicsPreset(const std::string& name, PinholeIntrinsics& k);
std::string intrinsicsPresetNames();

// Validates intrinsics (positive size and focal lengths), failing at `where`.
void checkIntrinsics(const PinholeIntrinsics& k, const YamlNode& where);

}  // namespace binsynth
