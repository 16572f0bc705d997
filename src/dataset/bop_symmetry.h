#pragma once
// Symmetries in BOP's models_info.json form (symmetries_discrete: row-major 4x4 in mm;
// symmetries_continuous: {axis, offset}), and the checks `binsynth validate` runs on them.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "assets/symmetry.h"
#include "assets/triangle_mesh.h"

namespace binsynth {

bool isProperRotation(const Mat3d& r);  // orthonormal, det +1 (within 1e-4)

// From a models_info.json entry; InputError naming `where` on a malformed one.
SymmetrySpec symmetriesFromJson(const nlohmann::json& entry, const std::string& where);
SymmetrySpec symmetriesFromModelsInfo(const std::filesystem::path& file, int objId);

// The models_info.json fields (none when the spec is empty).
void addSymmetryFields(const SymmetrySpec& spec, nlohmann::json& entry);

// Problems with a spec for a model whose box is [lo, hi] (mm): transforms that are not proper
// rotations or that move the box centre out of the box, axes that are not unit vectors or miss
// the box.
std::vector<std::string> symmetryProblems(const SymmetrySpec& spec, const Vec3d& lo, const Vec3d& hi);

// How far the symmetries move the model off itself: the largest distance from a transformed
// vertex (up to 4000 of them) to the model's surface, per symmetry (continuous ones at seven
// angles); 0 for exact symmetries of an exact model.
std::vector<double> symmetryMisfit(const Model& model, const SymmetrySpec& spec);

}  // namespace binsynth
