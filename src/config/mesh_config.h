#pragma once
// The mesh keys shared by scene objects, physics parts and codebook models:
//   mesh: FILE (relative to the YAML file), units: mm | cm | m, repair: false
#include <filesystem>
#include <memory>

#include "assets/model_loader.h"
#include "config/yaml_node.h"

namespace binsynth {

// The file named by node[meshKey], resolved against node's YAML file.
std::filesystem::path meshPath(const YamlNode& node, const char* meshKey = "mesh");
// units (default: by file type) and repair, from node.
ModelLoadOptions parseModelLoadOptions(const YamlNode& node, const std::filesystem::path& path);
// Decodes every texture the model's file names (before anything is written); a missing or broken
// one is reported at meshNode.
void checkModelTextures(const Model& model, const YamlNode& meshNode, const std::filesystem::path& path);
// Loads node[meshKey] and checks its textures; mesh errors are reported at that key.
std::shared_ptr<const Model> loadMeshNode(const YamlNode& node, const char* meshKey = "mesh");

}  // namespace binsynth
