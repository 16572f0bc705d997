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

}  // namespace binsynth
