#pragma once
// YAML -> AAE training-set spec (docs/aae.md lists every key).
#include <filesystem>
#include <memory>
#include <vector>

#include "codebook/aae_training_set.h"
#include "config/yaml_node.h"

namespace binsynth {

struct AaeTrainJob {
  std::vector<std::shared_ptr<const Model>> models;  // the target, then the occluder models
  AaeTrainSpec spec;
};

// The `model:` key may be absent when `modelOverride` is given (the command's --models).
AaeTrainJob parseAaeTrainConfig(const YamlNode& root, const std::vector<std::filesystem::path>& materialDirs,
                                std::shared_ptr<const Model> modelOverride = nullptr);

}  // namespace binsynth
