#pragma once
// Light sources, in world coordinates (mm). Emission is linear RGB:
//  point/spot: radiant intensity [W/sr] = color * intensity
//  rect/sphere: emitted radiance [W/(m^2 sr)] = color * intensity, one-sided for rect
//  environment: radiance = color * intensity, or an equirectangular map times intensity
#include <string>

#include "core/math.h"

namespace binsynth {

enum class LightType { Point, Spot, Rect, Sphere, Environment };
const char* lightTypeName(LightType t);

struct Light {
  LightType type = LightType::Point;
  Vec3d position = Vec3d::Zero();
  Vec3d direction{0, 0, -1};  // spot axis; rect normal (the side that emits)
  Vec3f color{1, 1, 1};
  double intensity = 1.0;
  double spotAngleDeg = 30;     // half angle of the cone
  double spotFalloffDeg = 5;    // smooth edge width inside the cone
  Vec2d size{100, 100};         // rect width (along uAxis) and height (along vAxis)
  Vec3d uAxis{1, 0, 0}, vAxis{0, 1, 0};
  double radius = 10;           // sphere
  std::string envMap;           // absolute path of an equirectangular HDR/EXR, or empty
  double envRotationDeg = 0;    // turn of the map about world +z
};

// A horizontal rect light centred at `position`, emitting downwards (-z), sides along x and y.
Light downwardRectLight(const Vec3d& position, const Vec2d& size, double intensity);

}  // namespace binsynth
