#include "assets/gltf_loader.h"

// tinygltf is header-only; Debian's prebuilt libtinygltf.so was compiled with options that
// do not match its installed header (its FS callbacks come up unset and Model objects are
// freed with a different layout), so the implementation is compiled here, from that header.
// Images are not decoded by tinygltf (OpenImageIO reads them), hence no stb.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>

#include "core/error.h"

namespace binsynth {
namespace fs = std::filesystem;

namespace {

// Linear -> sRGB-encoded, in [0, 1] for inputs in [0, 1] (NaN stays NaN for validateModel).
float srgbEncode(float v) { return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f; }

// Textures are not decoded here: keeping only the file reference lets OpenImageIO read them
// (EXR, 16-bit PNG, ...) and keeps loading fast.
bool keepImageReference(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

struct Reader {
  const tinygltf::Model& gm;
  const fs::path& file;

  [[noreturn]] void fail(const std::string& msg) const { throw InputError(file.string() + ": " + msg); }

  // Returns pointer and stride of element i's bytes, with bounds checked against the buffer.
  const unsigned char* element(const tinygltf::Accessor& acc, size_t i, size_t elemSize) const {
    if (acc.bufferView < 0 || acc.bufferView >= static_cast<int>(gm.bufferViews.size())) fail("accessor without a valid buffer view");
    const auto& view = gm.bufferViews[acc.bufferView];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(gm.buffers.size())) fail("buffer view without a valid buffer");
    const auto& buf = gm.buffers[view.buffer].data;
    const size_t stride = view.byteStride ? view.byteStride : elemSize;
    const size_t off = view.byteOffset + acc.byteOffset + i * stride;
    if (off + elemSize > buf.size()) fail("accessor reads past the end of its buffer");
    return buf.data() + off;
  }

  std::vector<Vec3f> vec3(int accIndex) const {
    const auto& acc = gm.accessors.at(accIndex);
    if (acc.type != TINYGLTF_TYPE_VEC3 || acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) fail("expected a float VEC3 accessor");
    std::vector<Vec3f> out(acc.count);
    for (size_t i = 0; i < acc.count; ++i) std::memcpy(out[i].data(), element(acc, i, 12), 12);
    return out;
  }

  // COLOR_0: float, or normalised unsigned byte / short, VEC3 or VEC4 (alpha dropped); {} otherwise.
  std::vector<Vec3f> colors(int accIndex) const {
    const auto& acc = gm.accessors.at(accIndex);
    const int n = acc.type == TINYGLTF_TYPE_VEC3 ? 3 : acc.type == TINYGLTF_TYPE_VEC4 ? 4 : 0;
    const int ct = acc.componentType;
    const size_t cs = ct == TINYGLTF_COMPONENT_TYPE_FLOAT ? 4 : ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2 : ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ? 1 : 0;
    if (n == 0 || cs == 0 || (cs != 4 && !acc.normalized)) return {};
    std::vector<Vec3f> out(acc.count);
    for (size_t i = 0; i < acc.count; ++i) {
      const unsigned char* e = element(acc, i, cs * n);
      for (int c = 0; c < 3; ++c) {
        float v;
        if (cs == 4) std::memcpy(&v, e + 4 * c, 4);
        else if (cs == 2) { uint16_t u; std::memcpy(&u, e + 2 * c, 2); v = u / 65535.0f; }
        else v = e[c] / 255.0f;
        out[i][c] = v > 0 ? std::min(v, 1.0f) : 0.0f;  // NaN -> 0
      }
    }
    return out;
  }

  std::vector<Vec2f> vec2(int accIndex) const {
    const auto& acc = gm.accessors.at(accIndex);
    if (acc.type != TINYGLTF_TYPE_VEC2 || acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) return {};  // normalised ints: not supported
    std::vector<Vec2f> out(acc.count);
    for (size_t i = 0; i < acc.count; ++i) std::memcpy(out[i].data(), element(acc, i, 8), 8);
    return out;
  }

  std::vector<uint32_t> indices(int accIndex) const {
    const auto& acc = gm.accessors.at(accIndex);
    std::vector<uint32_t> out(acc.count);
    for (size_t i = 0; i < acc.count; ++i) {
      switch (acc.componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: out[i] = *element(acc, i, 1); break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t v; std::memcpy(&v, element(acc, i, 2), 2); out[i] = v; break; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: std::memcpy(&out[i], element(acc, i, 4), 4); break;
        default: fail("index accessor with an unsupported component type");
      }
    }
    return out;
  }

  std::string texturePath(int textureIndex) const {
    if (textureIndex < 0 || textureIndex >= static_cast<int>(gm.textures.size())) return {};
    const int src = gm.textures[textureIndex].source;
    if (src < 0 || src >= static_cast<int>(gm.images.size())) return {};
    const auto& img = gm.images[src];
    if (img.uri.empty() || img.uri.rfind("data:", 0) == 0) return {};  // embedded images: not referenced by file
    return (file.parent_path() / img.uri).lexically_normal().string();
  }
};

Eigen::Matrix4d nodeMatrix(const tinygltf::Node& n) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (n.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = n.matrix[c * 4 + r];  // glTF stores column-major
    return m;
  }
  Eigen::Affine3d a = Eigen::Affine3d::Identity();
  if (n.translation.size() == 3) a.translate(Vec3d(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4) a.rotate(Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
  if (n.scale.size() == 3) a.scale(Vec3d(n.scale[0], n.scale[1], n.scale[2]));
  return a.matrix();
}

void collect(const Reader& rd, int nodeIndex, const Eigen::Matrix4d& parent, Model& model, int depth) {
  if (depth > 64) rd.fail("node hierarchy deeper than 64 levels (a cycle?)");
  const auto& node = rd.gm.nodes.at(nodeIndex);
  const Eigen::Matrix4d xf = parent * nodeMatrix(node);
  const Mat3d nxf = xf.topLeftCorner<3, 3>().inverse().transpose();
  const bool flips = xf.topLeftCorner<3, 3>().determinant() < 0;
  if (node.mesh >= 0) {
    for (const auto& prim : rd.gm.meshes.at(node.mesh).primitives) {
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;
      auto pos = prim.attributes.find("POSITION");
      if (pos == prim.attributes.end()) continue;
      Model::Part part;
      part.materialSlot = prim.material;
      TriangleMesh& mesh = part.mesh;
      for (const Vec3f& p : rd.vec3(pos->second)) mesh.positions.push_back((xf * Vec4d(p.x(), p.y(), p.z(), 1.0)).head<3>().cast<float>());
      if (auto it = prim.attributes.find("NORMAL"); it != prim.attributes.end())
        for (const Vec3f& n : rd.vec3(it->second)) mesh.normals.push_back((nxf * n.cast<double>()).normalized().cast<float>());
      // glTF's UV origin is the image's top-left corner; binsynth's (OBJ's, PLY's) the bottom-left.
      if (auto it = prim.attributes.find("TEXCOORD_0"); it != prim.attributes.end())
        for (const Vec2f& uv : rd.vec2(it->second)) mesh.uvs.emplace_back(uv.x(), 1.0f - uv.y());
      // COLOR_0 is linear (the spec's "linear multiplier"); `colors` keeps the sRGB-encoded values.
      if (auto it = prim.attributes.find("COLOR_0"); it != prim.attributes.end()) {
        mesh.linearColors = rd.colors(it->second);
        for (const Vec3f& c : mesh.linearColors) mesh.colors.emplace_back(srgbEncode(c.x()), srgbEncode(c.y()), srgbEncode(c.z()));
      }
      if (!mesh.uvs.empty() && mesh.uvs.size() != mesh.positions.size()) mesh.uvs.clear();
      if (!mesh.colors.empty() && mesh.colors.size() != mesh.positions.size()) mesh.colors.clear(), mesh.linearColors.clear();
      if (!mesh.colors.empty()) model.vertexColors = true;
      if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) mesh.normals.clear();
      std::vector<uint32_t> idx;
      if (prim.indices >= 0) idx = rd.indices(prim.indices);
      else for (uint32_t i = 0; i < mesh.positions.size(); ++i) idx.push_back(i);
      for (size_t i = 0; i + 2 < idx.size(); i += 3)
        mesh.triangles.push_back(flips ? std::array<uint32_t, 3>{idx[i], idx[i + 2], idx[i + 1]}
                                       : std::array<uint32_t, 3>{idx[i], idx[i + 1], idx[i + 2]});
      model.parts.push_back(std::move(part));
    }
  }
  for (int child : node.children) collect(rd, child, xf, model, depth + 1);
}

}  // namespace

Model loadGltf(const fs::path& file) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keepImageReference, nullptr);
  tinygltf::Model gm;
  std::string err, warn;
  const bool binary = file.extension() == ".glb" || file.extension() == ".GLB";
  const bool ok = binary ? loader.LoadBinaryFromFile(&gm, &err, &warn, file.string())
                         : loader.LoadASCIIFromFile(&gm, &err, &warn, file.string());
  if (!ok) throw InputError(file.string() + ": cannot read glTF: " + (err.empty() ? warn : err));
  Reader rd{gm, file};
  Model model;
  model.source = file.string();
  for (size_t i = 0; i < gm.materials.size(); ++i) {
    const auto& gmat = gm.materials[i];
    Material m;
    m.name = gmat.name.empty() ? "material" + std::to_string(i) : gmat.name;
    const auto& pbr = gmat.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() >= 3) m.baseColor = Vec3f(float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]), float(pbr.baseColorFactor[2]));
    m.metallic = static_cast<float>(pbr.metallicFactor);
    m.roughness = static_cast<float>(pbr.roughnessFactor);
    m.fileMetallic = m.fileRoughness = true;  // glTF's defaults (1, 1) hold when the file omits them
    m.roughnessTexture = m.metallicTexture = rd.texturePath(pbr.metallicRoughnessTexture.index);
    m.roughnessChannel = 1, m.metallicChannel = 2;  // G and B
    m.baseColorTexture = rd.texturePath(pbr.baseColorTexture.index);
    m.normalTexture = rd.texturePath(gmat.normalTexture.index);
    m.normalScale = static_cast<float>(gmat.normalTexture.scale);
    if (auto it = gmat.extensions.find("KHR_materials_ior"); it != gmat.extensions.end() && it->second.Has("ior"))
      m.ior = static_cast<float>(it->second.Get("ior").GetNumberAsDouble());
    model.materials.push_back(m);
  }
  std::vector<int> roots;
  if (!gm.scenes.empty()) roots = gm.scenes[gm.defaultScene >= 0 ? gm.defaultScene : 0].nodes;
  else for (size_t i = 0; i < gm.nodes.size(); ++i) roots.push_back(static_cast<int>(i));
  try {
    for (int r : roots) collect(rd, r, Eigen::Matrix4d::Identity(), model, 0);
  } catch (const std::out_of_range&) {
    rd.fail("the file references a node, mesh or accessor that does not exist");
  }
  return model;
}

}  // namespace binsynth
