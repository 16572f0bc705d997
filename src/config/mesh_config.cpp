#include "config/mesh_config.h"

#include "assets/appearance.h"
#include "image/image_io.h"

#include <fmt/format.h>

namespace binsynth {
namespace fs = std::filesystem;

fs::path meshPath(const YamlNode& node, const char* meshKey) {
  return (fs::path(node.file()).parent_path() / node[meshKey].asString()).lexically_normal();
}

ModelLoadOptions parseModelLoadOptions(const YamlNode& node, const fs::path& path) {
  ModelLoadOptions opts;
  opts.units = defaultUnitFor(path);
  if (auto u = node.optional("units")) {
    try {
      opts.units = parseLengthUnit(u->asString());
    } catch (const std::invalid_argument& e) {
      u->fail(e.what());
    }
  }
  opts.dropDegenerate = node.getBool("repair", false);
  return opts;
}

void checkModelTextures(const Model& model, const YamlNode& meshNode, const fs::path& path) {
  for (const std::string& tex : modelTextureFiles(model))
    if (const std::string why = imageDecodeProblem(tex); !why.empty()) meshNode.fail(path.filename().string() + " names texture " + why);
}

std::shared_ptr<const Model> loadMeshNode(const YamlNode& node, const char* meshKey) {
  const fs::path path = meshPath(node, meshKey);
  const ModelLoadOptions opts = parseModelLoadOptions(node, path);
  std::shared_ptr<const Model> m;
  try {
    m = std::make_shared<const Model>(loadModel(path, opts));
  } catch (const InputError& e) {
    node[meshKey].fail(e.what());
  }
  // Parts are millimetres to metres across; anything else is a units mistake (or a damaged file).
  const double across = m->bounds().size().norm();
  if (!(across >= 0.01 && across <= 1e5))
    node[meshKey].fail(fmt::format("the mesh is {:.3g} mm across (after units); binsynth takes parts of 0.01 mm to 100 m: check units", across));
  checkModelTextures(*m, node[meshKey], path);
  return m;
}

}  // namespace binsynth
