#pragma once
// YAML -> path tracer settings:
//   render: {spp, max_bounces, diffuse_bounces, glossy_bounces, roulette_depth,
//            filter: blackman_harris | gaussian | box, filter_width, exposure,
//            noise_threshold, adaptive_min_samples, denoise}
#include <nlohmann/json.hpp>

#include "config/yaml_node.h"
#include "render/path_tracer.h"

namespace binsynth {

PathTracerSettings parseRenderSettings(const YamlNode& node, PathTracerSettings defaults = {});

// The settings as binsynth_dataset.json records them.
nlohmann::json renderRecord(const PathTracerSettings& s);

}  // namespace binsynth
