#pragma once
// Loads a model file into mm, checks it and fills in missing normals. The one place where
// units are converted: everything downstream is in mm.
#include <filesystem>
#include <string>

#include "assets/triangle_mesh.h"

namespace binsynth {

enum class LengthUnit { Millimetre, Centimetre, Metre };
double toMillimetres(LengthUnit u);
LengthUnit parseLengthUnit(const std::string& s);  // "mm", "cm", "m"; throws std::invalid_argument
LengthUnit defaultUnitFor(const std::filesystem::path& file);  // glTF: m (per spec); others: mm

struct ModelLoadOptions {
  LengthUnit units = LengthUnit::Millimetre;
  bool dropDegenerate = false;  // repair instead of failing on degenerate triangles
};

// Throws InputError naming the file and the problem (missing file, parse failure, NaN
// vertices, degenerate/out-of-range triangles, empty mesh).
Model loadModel(const std::filesystem::path& file, const ModelLoadOptions& options);

// Checks an in-memory model the same way (used for primitives and for tests).
void validateModel(Model& model, const std::string& what, bool dropDegenerate);

}  // namespace binsynth
