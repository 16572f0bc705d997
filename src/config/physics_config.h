#pragma once
// YAML -> physics settings shared by `binsynth drop` and the dataset job:
//   part: {mesh, units, repair, collision, collision_mesh, friction, restitution, density, material, obj_id}
//   bin: {inner_size, wall, friction, restitution, material}
//   drop: {gap_mm, wave_size}
//   simulation: {time_step, solver_iterations, max_time, wave_max_time, margin_mm, settle_speed_mm_s,
//                settle_angular_rad_s, settle_hold_s, linear_damping, angular_damping, max_speed_mm_s}
//   decomposition: {concavity, max_pieces, max_vertices_per_hull}
#include <memory>
#include <string>
#include <vector>

#include "assets/triangle_mesh.h"
#include "config/yaml_node.h"
#include "physics/bin_drop.h"

namespace binsynth {

struct PartConfig {
  std::shared_ptr<const Model> model;
  std::string material = "grey_abs";
  int objId = 1;
  CollisionMethod collision = CollisionMethod::Auto;
  std::shared_ptr<const Model> collisionMesh;  // optional user collision mesh
  double friction = 0.5, restitution = 0.05, density = 1.05;
};

// `extraKeys`: further keys the caller reads from the same mapping (a dataset's part types).
PartConfig parsePartConfig(const YamlNode& node, const std::vector<std::string>& extraKeys = {});
BinSpec parseBinSpec(const YamlNode& node, std::string* material);
void parseDropSettings(const YamlNode* drop, const YamlNode* simulation, DropSpec& spec);
DecompositionParams parseDecomposition(const YamlNode* node);

// [min, max] or a single number; validated min >= 1, min <= max.
std::pair<int, int> parseCountRange(const YamlNode& node);

}  // namespace binsynth
