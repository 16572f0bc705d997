#include "config/pose_config.h"

#include <cmath>

namespace binsynth {

Vec3d parseVec3(const YamlNode& node) {
  const auto v = node.asDoubles(3);
  return {v[0], v[1], v[2]};
}

Mat3d parseRotationMatrix(const YamlNode& node) {
  const auto v = node.asDoubles(9);
  Mat3d r;
  r << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
  const double orthoErr = (r * r.transpose() - Mat3d::Identity()).cwiseAbs().maxCoeff();
  if (orthoErr > 1e-4 || std::abs(r.determinant() - 1.0) > 1e-4)
    node.fail("not a rotation matrix (R R^T must be I and det R = +1; the 9 numbers are row-major)");
  // Re-orthonormalise so that 6-digit inputs do not accumulate error downstream.
  Eigen::JacobiSVD<Mat3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

Rigid3d parsePose(const YamlNode& pose) {
  pose.allowOnly({"t", "position", "R", "quaternion_wxyz", "euler_xyz_deg", "axis_angle_deg"});
  Rigid3d xf = Rigid3d::Identity();
  if (pose.has("t") && pose.has("position")) pose.fail("give either 't' or 'position', not both");
  if (auto t = pose.optional("t")) xf.translation() = parseVec3(*t);
  if (auto t = pose.optional("position")) xf.translation() = parseVec3(*t);
  int rotations = 0;
  for (const char* k : {"R", "quaternion_wxyz", "euler_xyz_deg", "axis_angle_deg"}) rotations += pose.has(k);
  if (rotations > 1) pose.fail("give at most one of R, quaternion_wxyz, euler_xyz_deg, axis_angle_deg");
  const double deg = 3.14159265358979323846 / 180.0;
  if (auto r = pose.optional("R")) xf.linear() = parseRotationMatrix(*r);
  if (auto q = pose.optional("quaternion_wxyz")) {
    const auto v = q->asDoubles(4);
    Eigen::Quaterniond quat(v[0], v[1], v[2], v[3]);
    if (quat.norm() < 1e-9) q->fail("quaternion has zero length");
    xf.linear() = quat.normalized().toRotationMatrix();
  }
  if (auto e = pose.optional("euler_xyz_deg")) {
    const auto v = e->asDoubles(3);
    xf.linear() = (Eigen::AngleAxisd(v[2] * deg, Vec3d::UnitZ()) * Eigen::AngleAxisd(v[1] * deg, Vec3d::UnitY()) *
                   Eigen::AngleAxisd(v[0] * deg, Vec3d::UnitX()))
                      .toRotationMatrix();
  }
  if (auto a = pose.optional("axis_angle_deg")) {
    const auto v = a->asDoubles(4);
    const Vec3d axis(v[0], v[1], v[2]);
    if (axis.norm() < 1e-9) a->fail("rotation axis has zero length");
    xf.linear() = Eigen::AngleAxisd(v[3] * deg, axis.normalized()).toRotationMatrix();
  }
  return xf;
}

}  // namespace binsynth
