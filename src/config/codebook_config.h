#pragma once
// YAML -> codebook spec (see docs/codebook.md for every key).
#include <filesystem>
#include <memory>

#include "codebook/codebook_builder.h"
#include "config/yaml_node.h"

namespace binsynth {

struct CodebookJob {
  std::shared_ptr<const Model> model;
  CodebookSpec spec;
};

// The `render:` block of codebook and AAE training configs, over the defaults in r.
void parseCodebookRender(const YamlNode& render, CodebookRenderSettings& r, const std::vector<std::filesystem::path>& materialDirs);

CodebookJob parseCodebookConfig(const YamlNode& root, const std::vector<std::filesystem::path>& materialDirs);

}  // namespace binsynth
