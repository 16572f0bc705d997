#pragma once
// YAML and models_info.json -> SymmetrySpec, shared by codebook configs and dataset part types:
//   symmetry: {discrete: [[16 numbers, row-major 4x4, translation in mm]],
//              continuous: [{axis: [x, y, z], offset: [x, y, z]}],
//              models_info: path/models_info.json, obj_id: N,   # or read them from BOP
//              continuous_steps: 72}                            # codebooks only
#include <filesystem>
#include "assets/symmetry.h"
#include "dataset/bop_symmetry.h"
#include "config/yaml_node.h"

namespace binsynth {

SymmetrySpec parseSymmetry(const YamlNode& node);

}  // namespace binsynth
