#include "config/material_library.h"

#include "image/image_io.h"

#include <algorithm>

#include "config/pose_config.h"

namespace binsynth {
namespace fs = std::filesystem;

#ifndef BINSYNTH_SHARE_DIR
#define BINSYNTH_SHARE_DIR "."
#endif

fs::path defaultMaterialsDir() { return fs::path(BINSYNTH_SHARE_DIR) / "materials"; }

MaterialLibrary::MaterialLibrary(std::vector<fs::path> searchDirs) : dirs_(std::move(searchDirs)) {}

bool MaterialLibrary::hasPreset(const std::string& name) const {
  for (const auto& d : dirs_)
    if (fs::is_regular_file(d / (name + ".yaml"))) return true;
  return false;
}

std::vector<std::string> MaterialLibrary::presetNames() const {
  std::vector<std::string> names;
  for (const auto& d : dirs_) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(d, ec))
      if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

Material MaterialLibrary::preset(const std::string& name, const YamlNode& where, const std::string& hint) const {
  if (auto it = cache_.find(name); it != cache_.end()) return it->second;
  for (const auto& d : dirs_) {
    const fs::path file = d / (name + ".yaml");
    if (!fs::is_regular_file(file)) continue;
    const YamlNode root = YamlNode::loadFile(file);
    // A preset may itself start from another preset; cycles are cut by the depth of the search.
    Material m = parseMaterial(root, name, *this);
    cache_[name] = m;
    return m;
  }
  std::string list;
  for (const auto& n : presetNames()) list += (list.empty() ? "" : ", ") + n;
  where.fail("unknown material '" + name + "' (presets: " + (list.empty() ? "none found" : list) + "; " + hint + ")");
}

static float unitInterval(const YamlNode& n) {
  const double v = n.asDouble();
  if (v < 0 || v > 1) n.fail("must be between 0 and 1");
  return static_cast<float>(v);
}

Material parseMaterial(const YamlNode& node, const std::string& name, const MaterialLibrary& library) {
  node.allowOnly({"preset", "description", "base_color", "base_color_texture", "roughness", "metallic", "ior", "specular",
                  "normal_texture", "normal_scale"});
  Material m;
  if (auto p = node.optional("preset")) {
    const std::string presetName = p->asString();
    if (presetName == name && !node.has("base_color")) p->fail("a material cannot be its own preset");
    m = library.preset(presetName, *p);
  }
  m.name = name;
  const fs::path dir = fs::path(node.file()).parent_path();
  if (auto c = node.optional("base_color")) {
    const Vec3d v = parseVec3(*c);
    if ((v.array() < 0).any() || (v.array() > 1).any()) c->fail("base_color components must be in [0, 1] (linear RGB)");
    m.baseColor = v.cast<float>();
  }
  // Textures are decoded now (a truncated or damaged file is refused before anything is written),
  // then again by the renderer's texture cache.
  auto texture = [&](const YamlNode& t) {
    const std::string f = (dir / t.asString()).lexically_normal().string();
    if (const std::string why = imageDecodeProblem(f); !why.empty()) t.fail(why);
    return f;
  };
  if (auto t = node.optional("base_color_texture")) m.baseColorTexture = texture(*t);
  if (auto t = node.optional("normal_texture")) m.normalTexture = texture(*t);
  if (auto v = node.optional("roughness")) m.roughness = unitInterval(*v);
  if (auto v = node.optional("metallic")) m.metallic = unitInterval(*v);
  if (auto v = node.optional("specular")) m.specular = unitInterval(*v);
  if (auto v = node.optional("normal_scale")) m.normalScale = static_cast<float>(v->asDouble());
  if (auto v = node.optional("ior")) {
    const double ior = v->asDouble();
    if (ior < 1.0 || ior > 4.0) v->fail("ior must be in [1, 4]");
    m.ior = static_cast<float>(ior);
  }
  for (const std::string* tex : {&m.baseColorTexture, &m.normalTexture})
    if (!tex->empty() && !fs::is_regular_file(*tex)) node.fail("texture file not found: " + *tex);
  return m;
}

std::vector<fs::path> configMaterialDirs(const fs::path& configFile) { return {configFile.parent_path() / "materials", defaultMaterialsDir()}; }

}  // namespace binsynth
