#include "assets/model_loader.h"

#include <fmt/format.h>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <stdexcept>

#include "assets/assimp_loader.h"
#include "assets/gltf_loader.h"
#include "assets/mesh_check.h"
#include "image/image_io.h"
#include "core/error.h"

namespace binsynth {
namespace fs = std::filesystem;

double toMillimetres(LengthUnit u) {
  switch (u) {
    case LengthUnit::Millimetre: return 1.0;
    case LengthUnit::Centimetre: return 10.0;
    case LengthUnit::Metre: return 1000.0;
  }
  return 1.0;
}

LengthUnit parseLengthUnit(const std::string& s) {
  if (s == "mm") return LengthUnit::Millimetre;
  if (s == "cm") return LengthUnit::Centimetre;
  if (s == "m") return LengthUnit::Metre;
  throw std::invalid_argument("unknown length unit '" + s + "' (use mm, cm or m)");
}

static std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

LengthUnit defaultUnitFor(const fs::path& file) {
  const std::string ext = lower(file.extension().string());
  return (ext == ".gltf" || ext == ".glb") ? LengthUnit::Metre : LengthUnit::Millimetre;
}

void validateModel(Model& model, const std::string& what, bool dropDegenerate) {
  if (model.parts.empty()) throw InputError(what + ": the mesh has no triangles");
  size_t dropped = 0;
  for (auto& part : model.parts) {
    MeshReport r = checkMesh(part.mesh);
    if (r.degenerateTriangles && dropDegenerate && !r.nonFiniteVertices && !r.outOfRangeTriangles) {
      dropped += dropDegenerateTriangles(part.mesh);
      r = checkMesh(part.mesh);
    }
    if (r.fatal()) {
      std::string hint;
      if (r.degenerateTriangles && !r.nonFiniteVertices && !r.outOfRangeTriangles && !r.empty)
        hint = " (set 'repair: true' on the object to drop degenerate triangles)";
      throw InputError(what + ": broken mesh: " + r.describe() + hint);
    }
    if (part.mesh.normals.size() != part.mesh.positions.size() || r.badNormals) computeVertexNormals(part.mesh);
    TriangleMesh& m = part.mesh;
    if (!m.colors.empty() && m.colors.size() != m.positions.size()) throw InputError(what + ": vertex colours are not one per vertex");
    for (const Vec3f& c : m.colors)
      if (!c.allFinite() || (c.array() < 0).any() || (c.array() > 1).any())
        throw InputError(fmt::format("{}: vertex {} has colour ({}, {}, {}), outside [0, 1]", what, &c - m.colors.data(), c.x(), c.y(), c.z()));
    // Files store sRGB-encoded colours (PLY, OBJ); a loader whose format stores linear ones
    // (glTF) fills linearColors itself.
    if (m.linearColors.size() != m.colors.size()) {
      m.linearColors.clear();
      for (const Vec3f& c : m.colors) m.linearColors.emplace_back(srgbToLinear(c.x()), srgbToLinear(c.y()), srgbToLinear(c.z()));
    }
  }
  if (dropped) spdlog::warn("{}: dropped {} degenerate triangles", what, dropped);
}

Model loadModel(const fs::path& file, const ModelLoadOptions& options) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw InputError(file.string() + ": mesh file not found (paths are relative to the file that names them)");
  const std::string ext = lower(file.extension().string());
  Model model = (ext == ".gltf" || ext == ".glb") ? loadGltf(file) : loadWithAssimp(file);
  const float s = static_cast<float>(toMillimetres(options.units));
  if (s != 1.0f)
    for (auto& part : model.parts)
      for (auto& p : part.mesh.positions) p *= s;
  validateModel(model, file.string(), options.dropDegenerate);
  return model;
}

}  // namespace binsynth
