#pragma once
// Pinhole camera with OpenCV conventions: x right, y down, z forward; the centre of pixel (i, j)
// is at image coordinates (i, j); s * [u, v, 1]^T = K * p_cam. An optional lens distortion
// (scene/lens_distortion.h) bends the rays: K stays the undistorted model.
#include "core/math.h"
#include "scene/lens_distortion.h"

namespace binsynth {

struct PinholeIntrinsics {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  LensDistortion distortion;  // none by default

  Mat3d K() const {
    Mat3d k;
    k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
    return k;
  }
  // Direction through image point (u, v) in camera coordinates, scaled so that z = 1: a hit at
  // parameter t along it has depth z = t exactly.
  // With a distortion, the ray the lens bends onto that point (outside the distortion's
  // one-to-one region: the ray at its edge; see rayInDomain).
  Vec3d camRayThrough(double u, double v) const {
    const Vec2d xd((u - cx) / fx, (v - cy) / fy);
    if (!distortion.any()) return {xd.x(), xd.y(), 1.0};
    const Vec2d x = distortion.undistort(xd);
    return {x.x(), x.y(), 1.0};
  }
  // The same ray, and whether (u, v) has one at all (always, without a distortion).
  bool rayInDomain(double u, double v, Vec3d& ray) const {
    bool ok = true;
    const Vec2d x = distortion.undistort(Vec2d((u - cx) / fx, (v - cy) / fy), &ok);
    ray = {x.x(), x.y(), 1.0};
    return ok;
  }
  // The image point of a camera-frame point in front of the camera (distorted, when there is a distortion).
  Vec2d project(const Vec3d& pCam) const {
    const Vec2d xd = distortion.distort(Vec2d(pCam.x() / pCam.z(), pCam.y() / pCam.z()));
    return {fx * xd.x() + cx, fy * xd.y() + cy};
  }
  // The same, false when the point lies outside the distortion's one-to-one region (its image
  // would fold back).
  bool projectInDomain(const Vec3d& pCam, Vec2d& uv) const {
    if (distortion.any() && !distortion.undistortedInDomain(Vec2d(pCam.x() / pCam.z(), pCam.y() / pCam.z()))) return false;
    uv = project(pCam);
    return true;
  }
};

struct PinholeCamera {
  PinholeIntrinsics intrinsics;
  Rigid3d worldFromCam = Rigid3d::Identity();

  Rigid3d camFromWorld() const { return worldFromCam.inverse(Eigen::Isometry); }
};

// OpenCV-style look-at: z toward the target, y down along -up (as seen in the image).
Rigid3d worldFromCamLookAt(const Vec3d& eye, const Vec3d& target, const Vec3d& up);

}  // namespace binsynth
