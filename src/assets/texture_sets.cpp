#include "assets/texture_sets.h"

#include <algorithm>
#include <cmath>

#include "image/image_io.h"

namespace binsynth {
namespace fs = std::filesystem;

namespace {

// NAME_<map>.<ext> in `folder`, or empty.
std::string mapFile(const fs::path& folder, const std::string& name, const std::string& map) {
  for (const char* ext : {".png", ".jpg", ".jpeg", ".exr", ".tif", ".tiff", ".PNG", ".JPG", ".JPEG"}) {
    const fs::path f = folder / (name + "_" + map + ext);
    std::error_code ec;
    if (fs::is_regular_file(f, ec)) return fs::absolute(f).lexically_normal().string();
  }
  return "";
}

}  // namespace

std::string scanTextureSets(const fs::path& dir, std::vector<TextureSet>& sets) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return "'" + dir.string() + "' is not a folder";
  sets.clear();
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_directory()) continue;
    TextureSet s;
    s.name = e.path().filename().string();
    s.color = mapFile(e.path(), s.name, "Color");
    if (s.color.empty()) continue;  // not a set
    s.roughness = mapFile(e.path(), s.name, "Roughness");
    s.metalness = mapFile(e.path(), s.name, "Metalness");
    s.normal = mapFile(e.path(), s.name, "NormalGL");
    if (s.normal.empty()) {
      s.normal = mapFile(e.path(), s.name, "NormalDX");
      s.normalDirectX = !s.normal.empty();
    }
    for (const std::string* f : {&s.color, &s.roughness, &s.metalness, &s.normal})
      if (!f->empty())
        if (const std::string why = imageDecodeProblem(*f); !why.empty()) return why + " (fix or remove the set)";
    sets.push_back(s);
  }
  if (sets.empty()) return "'" + dir.string() + "' holds no texture set (NAME/NAME_Color.png, the ambientCG layout)";
  std::sort(sets.begin(), sets.end(), [](const TextureSet& a, const TextureSet& b) { return a.name < b.name; });
  return "";
}

Material applyTextureSet(const Material& base, const TextureSet& set, double tileMm, double rotationDeg) {
  Material m = base;
  m.name = base.name + "+" + set.name;
  m.baseColor = Vec3f::Ones();
  m.baseColorTexture = set.color;
  m.baseColorImage.reset();
  m.vertexColors = false;
  if (!set.roughness.empty()) m.roughness = 1.0f, m.roughnessTexture = set.roughness, m.roughnessChannel = 0;
  if (!set.metalness.empty()) m.metallic = 1.0f, m.metallicTexture = set.metalness, m.metallicChannel = 0;
  m.normalTexture = set.normal;
  m.normalGreenDown = set.normalDirectX;
  m.projectionTileMm = static_cast<float>(tileMm);
  m.uvRotationCos = std::cos(rotationDeg * (3.14159265358979323846 / 180));
  m.uvRotationSin = std::sin(rotationDeg * (3.14159265358979323846 / 180));
  m.uvScale = Vec2f::Ones();
  return m;
}

}  // namespace binsynth
