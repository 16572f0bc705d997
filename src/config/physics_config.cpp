#include "config/physics_config.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "config/mesh_config.h"
#include "config/pose_config.h"

namespace binsynth {
namespace fs = std::filesystem;

static double positive(const YamlNode& n) {
  const double v = n.asDouble();
  if (!(v > 0)) n.fail("must be > 0");
  return v;
}
static double nonNegative(const YamlNode& n) {
  const double v = n.asDouble();
  if (v < 0) n.fail("must be >= 0");
  return v;
}

PartConfig parsePartConfig(const YamlNode& node, const std::vector<std::string>& extraKeys) {
  std::vector<std::string> keys{"mesh", "units", "repair", "collision", "collision_mesh", "friction", "restitution", "density", "material", "obj_id"};
  keys.insert(keys.end(), extraKeys.begin(), extraKeys.end());
  node.allowOnly(keys, " for a part");
  PartConfig p;
  p.model = loadMeshNode(node, "mesh");
  if (auto c = node.optional("collision")) {
    const std::string m = c->asString();
    if (m == "auto") p.collision = CollisionMethod::Auto;
    else if (m == "hull") p.collision = CollisionMethod::Hull;
    else if (m == "decompose") p.collision = CollisionMethod::Decompose;
    else c->fail("unknown collision method '" + m + "' (auto, hull, decompose)");
  }
  if (node.has("collision_mesh")) p.collisionMesh = loadMeshNode(node, "collision_mesh");
  if (auto v = node.optional("friction")) p.friction = nonNegative(*v);
  if (auto v = node.optional("restitution")) {
    p.restitution = nonNegative(*v);
    if (p.restitution > 1) v->fail("restitution must be in [0, 1]");
  }
  if (auto v = node.optional("density")) p.density = positive(*v);
  p.material = node.getString("material", p.material);
  if (auto v = node.optional("obj_id")) {
    p.objId = static_cast<int>(v->asIntIn(1, INT32_MAX));
  }
  return p;
}

BinSpec parseBinSpec(const YamlNode& node, std::string* material) {
  BinSpec b;
  node.allowOnly({"inner_size", "wall", "wall_slope_deg", "friction", "restitution", "material", "mesh", "units", "repair"}, " for a bin");
  if (node.has("mesh")) b.mesh = loadMeshNode(node, "mesh");
  const YamlNode sz = node["inner_size"];
  const Vec3d s = parseVec3(sz);
  if (!(s.minCoeff() > 0)) sz.fail("bin sizes must be > 0 (mm)");
  if (!(s.maxCoeff() <= 1e5)) sz.fail("bin sizes must be at most 1e5 mm (100 m)");
  b.innerSize = s;
  if (auto v = node.optional("wall")) {
    b.wall = positive(*v);
    if (b.wall > 1000) v->fail("wall must be in (0, 1000] mm");
  }
  if (auto v = node.optional("wall_slope_deg")) {
    if (b.mesh) v->fail("wall_slope_deg shapes binsynth's own bin; a bin mesh has its own walls");
    b.wallSlopeDeg = v->asDoubleIn(0, 45);
    // The floor is 2 z tan(slope) smaller than the opening each way: it must stay a floor.
    const double floorMin = std::min(s.x(), s.y()) - 2 * s.z() * std::tan(b.wallSlopeDeg * 3.14159265358979323846 / 180);
    if (floorMin < 1) v->fail(fmt::format("walls leaning {} deg over {} mm leave no floor ({:.1f} mm); give a smaller slope", b.wallSlopeDeg, s.z(), floorMin));
  }
  if (auto v = node.optional("friction")) {
    b.friction = nonNegative(*v);
    if (b.friction > 10) v->fail("friction must be in [0, 10]");
  }
  if (auto v = node.optional("restitution")) {
    b.restitution = nonNegative(*v);
    if (b.restitution > 1) v->fail("restitution must be in [0, 1]");
  }
  if (material) *material = node.getString("material", "blue_bin");
  return b;
}

void parseDropSettings(const YamlNode* drop, const YamlNode* simulation, DropSpec& spec) {
  if (drop) {
    drop->allowOnly({"gap_mm", "wave_size", "strict"}, " for drop");
    if (auto v = drop->optional("strict")) spec.strict = v->asBool();
    if (auto v = drop->optional("gap_mm")) spec.dropGap = nonNegative(*v);
    if (auto v = drop->optional("wave_size")) {
      spec.waveSize = static_cast<int>(v->asIntIn(0, 1'000'000));
    }
  }
  if (simulation) {
    const YamlNode& s = *simulation;
    s.allowOnly({"time_step", "solver_iterations", "max_time", "wave_max_time", "margin_mm", "settle_speed_mm_s", "settle_angular_rad_s",
                 "settle_hold_s", "linear_damping", "angular_damping", "max_speed_mm_s", "freeze"},
                " for simulation");
    SimulationParams& p = spec.sim;
    if (auto v = s.optional("time_step")) {
      p.timeStep = positive(*v);
      if (p.timeStep > 1.0 / 60) v->fail("time_step above 1/60 s lets 2-4 cm parts tunnel; use 1/240 (default) to 1/60");
      if (p.timeStep < 1e-5) v->fail("time_step must be at least 1e-5 s (1/240 is the default)");
    }
    if (auto v = s.optional("solver_iterations")) {
      p.solverIterations = static_cast<int>(v->asIntIn(1, 1000));
    }
    if (auto v = s.optional("max_time")) p.maxTime = positive(*v);
    if (auto v = s.optional("wave_max_time")) p.waveMaxTime = positive(*v);
    // A bound on the work: at most 10^7 steps (the defaults take 4800).
    if (p.maxTime / p.timeStep > 1e7)
      (s.has("max_time") ? s["max_time"] : s["time_step"])
          .fail(fmt::format("max_time / time_step is {:.3g} steps; at most 1e7 (20 s at 1/240 s is 4800)", p.maxTime / p.timeStep));
    if (p.waveMaxTime / p.timeStep > 1e7)
      (s.has("wave_max_time") ? s["wave_max_time"] : s["time_step"])
          .fail(fmt::format("wave_max_time / time_step is {:.3g} steps; at most 1e7", p.waveMaxTime / p.timeStep));
    if (auto v = s.optional("margin_mm")) {
      p.margin = nonNegative(*v);
      if (p.margin > 0.5) v->fail("collision margin above 0.5 mm leaves visible gaps between parts");
    }
    if (auto v = s.optional("settle_speed_mm_s")) p.settleSpeed = positive(*v);
    if (auto v = s.optional("settle_angular_rad_s")) p.settleAngularSpeed = positive(*v);
    if (auto v = s.optional("settle_hold_s")) p.settleHold = nonNegative(*v);
    if (auto v = s.optional("linear_damping")) p.linearDamping = nonNegative(*v);
    if (auto v = s.optional("angular_damping")) p.angularDamping = nonNegative(*v);
    if (auto v = s.optional("max_speed_mm_s")) p.maxSpeed = positive(*v);
    if (auto v = s.optional("freeze")) {
      const std::string f = v->asString();
      if (f == "none") p.freeze = FreezeMode::None;
      else if (f == "buried") p.freeze = FreezeMode::Buried;
      else if (f == "settled") p.freeze = FreezeMode::Settled;
      else v->fail("unknown freeze mode '" + f + "' (none, buried, settled)");
    }
    if (p.linearDamping > 1 || p.angularDamping > 1) s.fail("damping values are fractions in [0, 1]");
  }
}

DecompositionParams parseDecomposition(const YamlNode* node) {
  DecompositionParams d;
  if (!node) return d;
  node->allowOnly({"max_excess_mm", "max_depth_mm", "max_normal_angle_deg", "max_vertices_per_hull", "coverage_tolerance_mm"},
                  " for decomposition (HACD's concavity and max_pieces are gone: pieces now enclose the mesh, see docs/physics.md)");
  if (auto v = node->optional("max_excess_mm")) {
    d.patches.maxExcess = positive(*v);
    if (d.patches.maxExcess < 0.05 || d.patches.maxExcess > 5) v->fail("max_excess_mm must be in [0.05, 5]");
  }
  if (auto v = node->optional("max_depth_mm")) d.patches.maxDepth = positive(*v);
  if (auto v = node->optional("max_normal_angle_deg")) {
    d.patches.maxNormalAngleDeg = positive(*v);
    if (d.patches.maxNormalAngleDeg > 85) v->fail("max_normal_angle_deg must be in (0, 85]");
  }
  if (auto v = node->optional("max_vertices_per_hull")) {
    const int64_t n = v->asInt();
    if (n < 8 || n > 4096) v->fail("max_vertices_per_hull must be in [8, 4096]");
    d.maxVerticesPerHull = d.patches.maxHullVertices = static_cast<int>(n);
  }
  if (auto v = node->optional("coverage_tolerance_mm")) {
    d.coverageTolerance = positive(*v);
    if (d.coverageTolerance > 0.5) v->fail("coverage_tolerance_mm above 0.5 lets render meshes overlap visibly");
  }
  return d;
}

std::pair<int, int> parseCountRange(const YamlNode& node) {
  int lo, hi;
  if (node.isSequence()) {
    const auto v = node.asDoubles(2);
    for (double c : v)
      if (!(c >= 1 && c <= 1'000'000)) node.fail("counts must be in [1, 1e6]");
    lo = static_cast<int>(v[0]);
    hi = static_cast<int>(v[1]);
    if (v[0] != lo || v[1] != hi) node.fail("counts must be whole numbers");
  } else {
    lo = hi = static_cast<int>(node.asIntIn(1, 1'000'000));
  }
  if (lo < 1) node.fail("count must be >= 1");
  if (lo > hi) node.fail("count range [min, max] has min > max");
  return {lo, hi};
}

}  // namespace binsynth
