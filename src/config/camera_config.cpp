#include "config/camera_config.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "config/pose_config.h"

namespace binsynth {

bool intrinsicsPreset(const std::string& name, PinholeIntrinsics& k) {
  // Nominal values of common sensors (datasheet-level, not a calibration of any one unit).
  if (name == "azure_kinect_720p") k = {1280, 720, 607.0, 607.0, 639.5, 365.5, {}};
  else if (name == "azure_kinect_720p_half") k = {640, 360, 303.5, 303.5, 319.5, 182.5, {}};
  else if (name == "realsense_d435_640x480") k = {640, 480, 615.0, 615.0, 319.5, 239.5, {}};
  else if (name == "linemod_640x480") k = {640, 480, 572.4114, 573.57043, 325.2611, 242.04899, {}};
  else return false;
  return true;
}


std::string intrinsicsPresetNames() { return "azure_kinect_720p, azure_kinect_720p_half, realsense_d435_640x480, linemod_640x480"; }

void checkIntrinsics(const PinholeIntrinsics& k, const YamlNode& where) {
  if (k.width <= 0 || k.height <= 0)
    where.fail("image size must be positive, got " + std::to_string(k.width) + "x" + std::to_string(k.height));
  if (k.width > 32768 || k.height > 32768) where.fail("image size over 32768 pixels per side");
  if (!(k.fx > 0) || !(k.fy > 0)) where.fail("focal lengths fx and fy must be > 0");
  // Beyond these a camera sees a fraction of a degree, or its principal point lies far off the
  // image: a typo (a value in another unit), never a bin camera.
  const double maxF = 100.0 * std::max(k.width, k.height), minF = 1e-3 * std::max(k.width, k.height);
  if (k.fx < minF || k.fy < minF)
    where.fail("focal lengths fx " + std::to_string(k.fx) + " and fy " + std::to_string(k.fy) + " px: at least 1/1000 of the image size (" +
               std::to_string(minF) + " px, a field of view near 180 degrees)");
  if (k.fx > maxF || k.fy > maxF)
    where.fail("focal lengths fx " + std::to_string(k.fx) + " and fy " + std::to_string(k.fy) + " px: at most 100 x the image size (" +
               std::to_string(int(maxF)) + " px, a field of view under 0.6 degrees)");
  if (std::abs(k.cx - 0.5 * (k.width - 1)) > k.width || std::abs(k.cy - 0.5 * (k.height - 1)) > k.height)
    where.fail("principal point cx, cy more than one image size away from the image centre");
}

PinholeIntrinsics parseIntrinsics(const YamlNode& cam) {
  PinholeIntrinsics k;
  const auto res = cam["resolution"];
  const auto wh = res.asDoubles(2);
  if (wh[0] != std::floor(wh[0]) || wh[1] != std::floor(wh[1])) res.fail("resolution must be whole pixels");
  if (!(wh[0] >= 1 && wh[1] >= 1)) res.fail("image size must be positive");
  if (!(wh[0] <= 16384 && wh[1] <= 16384)) res.fail("resolution must be at most 16384 pixels each way");
  k.width = static_cast<int>(wh[0]);
  k.height = static_cast<int>(wh[1]);
  if (k.width <= 0 || k.height <= 0) res.fail("image size must be positive, got " + std::to_string(k.width) + "x" + std::to_string(k.height));
  const bool hasK = cam.has("intrinsics"), hasFov = cam.has("fov_deg");
  if (hasK == hasFov) cam.fail("give exactly one of 'intrinsics' {fx, fy, cx, cy} or 'fov_deg'");
  if (hasK) {
    const auto in = cam["intrinsics"];
    in.allowOnly({"fx", "fy", "cx", "cy"});
    k.fx = in["fx"].asDouble();
    k.fy = in["fy"].asDouble();
    k.cx = in["cx"].asDouble();
    k.cy = in["cy"].asDouble();
    if (!(k.fx > 0)) in["fx"].fail("must be > 0 (focal length in pixels)");
    if (!(k.fy > 0)) in["fy"].fail("must be > 0 (focal length in pixels)");
  } else {
    const auto fovNode = cam["fov_deg"];
    const double fov = fovNode.asDouble();
    if (!(fov > 0 && fov < 179)) fovNode.fail("must be in (0, 179) degrees");
    // OpenCV convention: pixel centres at integers, so the image spans [-0.5, W-0.5].
    k.fx = k.fy = 0.5 * k.width / std::tan(0.5 * fov * 3.14159265358979323846 / 180.0);
    k.cx = 0.5 * (k.width - 1);
    k.cy = 0.5 * (k.height - 1);
  }
  checkIntrinsics(k, res);
  return k;
}

LensDistortion parseDistortion(const YamlNode& node, const PinholeIntrinsics& k) {
  static const char* const kNames[8] = {"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"};
  std::array<double, 8> c{};
  if (node.isMap()) {
    node.allowOnly({"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"}, " for distortion");
    for (int i = 0; i < 8; ++i)
      if (auto v = node.optional(kNames[i])) c[i] = v->asDouble();
  } else {
    const std::vector<double> v = node.asDoubles(0);
    if (v.size() != 4 && v.size() != 5 && v.size() != 8)
      node.fail("give 4, 5 or 8 coefficients in OpenCV's order [k1, k2, p1, p2, k3, k4, k5, k6], got " + std::to_string(v.size()));
    std::copy(v.begin(), v.end(), c.begin());
  }
  for (int i = 0; i < 8; ++i)
    if (!std::isfinite(c[i]) || std::abs(c[i]) > 1e4) node.fail(fmt::format("{} = {} is not a finite coefficient of sensible size (|v| <= 1e4)", kNames[i], c[i]));
  const LensDistortion d(c);
  // Every image point (and a 2 px rim, for the pixel filter) must have one ray.
  double worst = 0;
  bool folds = false;
  for (double u : {-2.5, 0.5 * (k.width - 1), k.width + 1.5})
    for (double v : {-2.5, 0.5 * (k.height - 1), k.height + 1.5}) {
      const Vec2d xd((u - k.cx) / k.fx, (v - k.cy) / k.fy);
      worst = std::max(worst, xd.norm());
      folds |= !d.distortedInDomain(xd);
    }
  if (folds)
    node.fail(fmt::format("this lens model folds over inside the image: its radial map stops growing at a distorted radius of {:.3f} "
                          "(normalised), but the image reaches {:.3f}; check the coefficients and their order (OpenCV's k1, k2, p1, p2, k3)",
                          d.validDistortedRadius(), worst));
  return d;
}

Rigid3d parseWorldFromCam(const YamlNode& pose) {
  pose.allowOnly({"look_at", "cam_R_w2c", "cam_t_w2c"});
  if (auto la = pose.optional("look_at")) {
    if (pose.has("cam_R_w2c") || pose.has("cam_t_w2c")) pose.fail("give either look_at or cam_R_w2c/cam_t_w2c");
    la->allowOnly({"eye", "target", "up"});
    const Vec3d eye = parseVec3((*la)["eye"]);
    const Vec3d target = parseVec3((*la)["target"]);
    const Vec3d up = la->has("up") ? parseVec3((*la)["up"]) : Vec3d(0, 0, 1);
    if ((target - eye).norm() < 1e-9) la->fail("eye and target are the same point");
    if ((target - eye).normalized().cross(up.normalized()).norm() < 1e-6) la->fail("'up' is parallel to the viewing direction; pick another up vector");
    return worldFromCamLookAt(eye, target, up);
  }
  Rigid3d camFromWorld = Rigid3d::Identity();
  camFromWorld.linear() = parseRotationMatrix(pose["cam_R_w2c"]);
  camFromWorld.translation() = parseVec3(pose["cam_t_w2c"]);
  return camFromWorld.inverse(Eigen::Isometry);
}

PinholeCamera parseCamera(const YamlNode& cam) {
  cam.allowOnly({"resolution", "intrinsics", "fov_deg", "pose", "distortion"});
  PinholeCamera c;
  c.intrinsics = parseIntrinsics(cam);
  if (auto d = cam.optional("distortion")) c.intrinsics.distortion = parseDistortion(*d, c.intrinsics);
  c.worldFromCam = parseWorldFromCam(cam["pose"]);
  return c;
}

}  // namespace binsynth
