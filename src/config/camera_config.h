#pragma once
// YAML -> camera. Keys (see docs/scene-format.md):
//   resolution: [W, H]
//   intrinsics: {fx, fy, cx, cy}   or   fov_deg: horizontal field of view (cx, cy at the centre)
//   pose: {look_at: {eye, target, up}}  or  {cam_R_w2c: [9 row-major], cam_t_w2c: [3 mm]}
#include "config/yaml_node.h"
#include "scene/camera.h"

namespace binsynth {

PinholeIntrinsics parseIntrinsics(const YamlNode& camera);
Rigid3d parseWorldFromCam(const YamlNode& pose);
PinholeCamera parseCamera(const YamlNode& camera);

// Validates intrinsics (positive size and focal lengths), failing at `where`.
void checkIntrinsics(const PinholeIntrinsics& k, const YamlNode& where);

}  // namespace binsynth
