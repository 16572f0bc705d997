#pragma once
// Camera fields of BOP's JSON files: row-major matrices, vectors and the lens distortion key
// `cam_dist` (OpenCV's coefficient order, docs/sensors.md), shared by the writers and readers.
#include <string>

#include <nlohmann/json.hpp>

#include "scene/camera.h"

namespace binsynth {

nlohmann::json rowMajorJson(const Mat3d& m);
nlohmann::json vec3Json(const Vec3d& v);
// Adds "cam_dist" ([k1, k2, p1, p2, k3], or 8 numbers with rational terms) when `k` has a
// distortion; leaves `j` as it was otherwise.
void addDistortionJson(const PinholeIntrinsics& k, nlohmann::json& j);
// Reads "cam_K" (fx, fy, cx, cy; the size is left as it was) and "cam_dist" (none: no
// distortion) of a scene_camera entry into `k`. Returns a problem text, empty when fine.
std::string readIntrinsicsJson(const nlohmann::json& entry, PinholeIntrinsics& k);

}  // namespace binsynth
