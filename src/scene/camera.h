#pragma once
// Pinhole camera with OpenCV conventions: x right, y down, z forward; the centre of pixel (i, j)
// is at image coordinates (i, j); s * [u, v, 1]^T = K * p_cam.
#include "core/math.h"

namespace binsynth {

struct PinholeIntrinsics {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;

  Mat3d K() const {
    Mat3d k;
    k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
    return k;
  }
  // Direction through image point (u, v) in camera coordinates, scaled so that z = 1: a hit at
  // parameter t along it has depth z = t exactly.
  Vec3d camRayThrough(double u, double v) const { return {(u - cx) / fx, (v - cy) / fy, 1.0}; }
  Vec2d project(const Vec3d& pCam) const { return {fx * pCam.x() / pCam.z() + cx, fy * pCam.y() / pCam.z() + cy}; }
};

struct PinholeCamera {
  PinholeIntrinsics intrinsics;
  Rigid3d worldFromCam = Rigid3d::Identity();

  Rigid3d camFromWorld() const { return worldFromCam.inverse(Eigen::Isometry); }
};

// OpenCV-style look-at: z toward the target, y down along -up (as seen in the image).
Rigid3d worldFromCamLookAt(const Vec3d& eye, const Vec3d& target, const Vec3d& up);

}  // namespace binsynth
