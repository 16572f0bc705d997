#include "scene/camera.h"

#include <stdexcept>

namespace binsynth {

Rigid3d worldFromCamLookAt(const Vec3d& eye, const Vec3d& target, const Vec3d& up) {
  const Vec3d z = (target - eye).normalized();
  Vec3d x = z.cross(up);
  if (!(x.norm() > 1e-9)) throw std::invalid_argument("look-at: 'up' is parallel to the viewing direction");
  x.normalize();
  const Vec3d y = z.cross(x);
  Rigid3d worldFromCam = Rigid3d::Identity();
  worldFromCam.linear().col(0) = x;
  worldFromCam.linear().col(1) = y;
  worldFromCam.linear().col(2) = z;
  worldFromCam.translation() = eye;
  return worldFromCam;
}

}  // namespace binsynth
