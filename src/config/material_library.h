#pragma once
// Named material presets, one YAML file per preset (materials/<name>.yaml), looked up in a list
// of folders. A material in YAML is either a full parameter set or {preset: NAME, ...overrides}.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "assets/material.h"
#include "config/yaml_node.h"

namespace binsynth {

class MaterialLibrary {
 public:
  explicit MaterialLibrary(std::vector<std::filesystem::path> searchDirs);

  // The preset NAME, or an InputError at `where` that lists the presets that exist and ends with
  // `hint` (where else a material can come from, in that kind of file).
  Material preset(const std::string& name, const YamlNode& where,
                  const std::string& hint = "or define it under 'materials:' in the scene file") const;
  bool hasPreset(const std::string& name) const;
  std::vector<std::string> presetNames() const;

 private:
  std::vector<std::filesystem::path> dirs_;
  mutable std::map<std::string, Material> cache_;
};

// Parses a material map; `base` supplies defaults (a preset or the built-in default).
// Keys: preset, base_color, base_color_texture, roughness, metallic, ior, specular,
// normal_texture, normal_scale. Texture paths are relative to the YAML file.
Material parseMaterial(const YamlNode& node, const std::string& name, const MaterialLibrary& library);

// The built-in folder of presets shipped with binsynth.
std::filesystem::path defaultMaterialsDir();
// Where a config file's preset names are looked up: its own materials/ folder, then binsynth's.
std::vector<std::filesystem::path> configMaterialDirs(const std::filesystem::path& configFile);

}  // namespace binsynth
