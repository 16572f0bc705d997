#include "dataset/camera_json.h"

#include <algorithm>

namespace binsynth {
using nlohmann::json;

json rowMajorJson(const Mat3d& m) {
  json a = json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a.push_back(m(r, c));
  return a;
}

json vec3Json(const Vec3d& v) { return json::array({v.x(), v.y(), v.z()}); }

void addDistortionJson(const PinholeIntrinsics& k, json& j) {
  if (!k.distortion.any()) return;
  const auto& c = k.distortion.coefficients();
  json a = json::array();
  for (int i = 0; i < (k.distortion.rational() ? 8 : 5); ++i) a.push_back(c[i]);
  j["cam_dist"] = a;
}

std::string readIntrinsicsJson(const json& entry, PinholeIntrinsics& k) {
  const json& K = entry.contains("cam_K") ? entry["cam_K"] : json();
  if (!K.is_array() || K.size() != 9 || !std::all_of(K.begin(), K.end(), [](const json& v) { return v.is_number(); }))
    return "cam_K must be 9 numbers";
  k.fx = K[0], k.cx = K[2], k.fy = K[4], k.cy = K[5];
  k.distortion = LensDistortion();
  if (!entry.contains("cam_dist")) return "";
  const json& a = entry["cam_dist"];
  if (!a.is_array() || (a.size() != 4 && a.size() != 5 && a.size() != 8)) return "cam_dist must be 4, 5 or 8 numbers (OpenCV's order)";
  std::array<double, 8> c{};
  for (size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_number()) return "cam_dist must be 4, 5 or 8 numbers (OpenCV's order)";
    c[i] = a[i].get<double>();
  }
  k.distortion = LensDistortion(c);
  return "";
}

}  // namespace binsynth
