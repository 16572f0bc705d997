#include "config/mesh_config.h"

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

std::shared_ptr<const Model> loadMeshNode(const YamlNode& node, const char* meshKey) {
  const fs::path path = meshPath(node, meshKey);
  const ModelLoadOptions opts = parseModelLoadOptions(node, path);
  try {
    return std::make_shared<const Model>(loadModel(path, opts));
  } catch (const InputError& e) {
    node[meshKey].fail(e.what());
  }
}

}  // namespace binsynth
