#pragma once
// YAML -> path tracer settings:
//   render: {spp, max_bounces, diffuse_bounces, glossy_bounces, roulette_depth,
//            filter: blackman_harris | gaussian | box, filter_width, exposure,
//            noise_threshold, adaptive_min_samples, denoise}
#include <nlohmann/json.hpp>
#include <string>

#include "config/yaml_node.h"
#include "render/path_tracer.h"

namespace binsynth {

PathTracerSettings parseRenderSettings(const YamlNode& node, PathTracerSettings defaults = {});

// What is in force, for log lines: "3 spp (instance edges and thin rims x8), denoiser on, 3
// bounces" or "16 spp, denoiser off, 3 bounces", with adaptive sampling when on.
std::string renderSummary(const PathTracerSettings& s);

// The settings as binsynth_dataset.json records them.
nlohmann::json renderRecord(const PathTracerSettings& s);

}  // namespace binsynth
