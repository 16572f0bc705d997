#include "scene/light.h"

namespace binsynth {

const char* lightTypeName(LightType t) {
  switch (t) {
    case LightType::Point: return "point";
    case LightType::Spot: return "spot";
    case LightType::Rect: return "rect";
    case LightType::Sphere: return "sphere";
    case LightType::Environment: return "environment";
  }
  return "?";
}

Light downwardRectLight(const Vec3d& position, const Vec2d& size, double intensity) {
  Light l;
  l.type = LightType::Rect;
  l.position = position;
  l.direction = Vec3d(0, 0, -1);
  l.size = size;
  l.uAxis = Vec3d(1, 0, 0);
  l.vAxis = Vec3d(0, -1, 0);  // u x v = direction
  l.intensity = intensity;
  return l;
}

}  // namespace binsynth
