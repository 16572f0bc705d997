#pragma once
// YAML -> rigid transform. A pose is a map with a translation `t` (mm, alias `position`) and at
// most one rotation: `R` (9 numbers, row-major), `quaternion_wxyz` (4), `euler_xyz_deg` (3,
// applied x then y then z about fixed axes), `axis_angle_deg` ([x, y, z, degrees]).
#include "config/yaml_node.h"
#include "core/math.h"

namespace binsynth {

Rigid3d parsePose(const YamlNode& pose);
// Row-major 9 numbers -> rotation, checked orthonormal with det +1 (tolerance 1e-4).
Mat3d parseRotationMatrix(const YamlNode& node);
Vec3d parseVec3(const YamlNode& node);

}  // namespace binsynth
