#pragma once
// YAML -> light. See docs/scene-format.md for every key.
#include "config/yaml_node.h"
#include "scene/light.h"

namespace binsynth {

Light parseLight(const YamlNode& node);

// Black body colour (linear sRGB, max component 1) for a temperature in kelvin, 1000-40000.
Vec3f blackbodyRgb(double kelvin);

}  // namespace binsynth
