#include "assets/appearance.h"

#include <algorithm>

namespace binsynth {

std::vector<Material> partMaterials(const Model& model, const Material& preset, FileAppearance mode) {
  std::vector<Material> out;
  for (const Model::Part& part : model.parts) {
    Material m = preset;
    if (mode == FileAppearance::Use) {
      const bool fileMaterial = part.materialSlot >= 0 && part.materialSlot < static_cast<int>(model.materials.size());
      if (fileMaterial) {
        const Material& f = model.materials[part.materialSlot];
        m.name = preset.name + "+" + f.name;
        m.baseColor = f.baseColor;
        m.baseColorTexture = f.baseColorTexture;
        m.normalTexture = f.normalTexture;
        m.normalScale = f.normalScale;
        m.roughnessTexture = f.roughnessTexture, m.roughnessChannel = f.roughnessChannel;
        m.metallicTexture = f.metallicTexture, m.metallicChannel = f.metallicChannel;
        if (f.fileRoughness) m.roughness = f.roughness;
        if (f.fileMetallic) m.metallic = f.metallic;
        if (!f.baseColorTexture.empty()) m.baseColorImage.reset();
      }
      if (!part.mesh.colors.empty()) {
        m.vertexColors = true;
        if (!fileMaterial) m.baseColor = Vec3f::Ones();
      }
    }
    out.push_back(m);
  }
  return out;
}

bool hasFileAppearance(const Model& model) {
  if (model.vertexColors) return true;
  for (const Model::Part& p : model.parts)
    if (p.materialSlot >= 0 && p.materialSlot < static_cast<int>(model.materials.size())) return true;
  return false;
}

std::vector<std::string> modelTextureFiles(const Model& model) {
  std::vector<std::string> files;
  for (const Material& m : model.materials)
    for (const std::string* f : {&m.baseColorTexture, &m.normalTexture, &m.roughnessTexture, &m.metallicTexture})
      if (!f->empty() && std::find(files.begin(), files.end(), *f) == files.end()) files.push_back(*f);
  return files;
}

}  // namespace binsynth
