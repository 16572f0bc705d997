#pragma once
// YAML -> path tracer settings:
//   render: {spp, max_bounces, diffuse_bounces, glossy_bounces, roulette_depth,
//            filter: blackman_harris | gaussian | box, filter_width, exposure}
#include "config/yaml_node.h"
#include "render/path_tracer.h"

namespace binsynth {

PathTracerSettings parseRenderSettings(const YamlNode& node, PathTracerSettings defaults = {});

}  // namespace binsynth
