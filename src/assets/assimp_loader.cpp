#include "assets/assimp_loader.h"

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>

#include <algorithm>
#include <cctype>

#include "core/error.h"

namespace binsynth {
namespace fs = std::filesystem;

static Material convertMaterial(const aiMaterial* m, const fs::path& dir, int index) {
  Material out;
  aiString name;
  out.name = (m->Get(AI_MATKEY_NAME, name) == AI_SUCCESS && name.length) ? name.C_Str() : "material" + std::to_string(index);
  aiColor4D c;
  if (m->Get(AI_MATKEY_BASE_COLOR, c) == AI_SUCCESS || m->Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS)
    out.baseColor = Vec3f(c.r, c.g, c.b);
  float f;
  if (m->Get(AI_MATKEY_ROUGHNESS_FACTOR, f) == AI_SUCCESS) out.roughness = f, out.fileRoughness = true;
  if (m->Get(AI_MATKEY_METALLIC_FACTOR, f) == AI_SUCCESS) out.metallic = f, out.fileMetallic = true;
  aiString tex;
  if (m->GetTexture(aiTextureType_BASE_COLOR, 0, &tex) == AI_SUCCESS || m->GetTexture(aiTextureType_DIFFUSE, 0, &tex) == AI_SUCCESS)
    if (tex.length && tex.C_Str()[0] != '*') out.baseColorTexture = (dir / tex.C_Str()).lexically_normal().string();
  if (m->GetTexture(aiTextureType_NORMALS, 0, &tex) == AI_SUCCESS && tex.length && tex.C_Str()[0] != '*')
    out.normalTexture = (dir / tex.C_Str()).lexically_normal().string();
  return out;
}

static void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, Model& model) {
  const aiMatrix4x4 xf = parent * node->mTransformation;
  aiMatrix3x3 nxf(xf);
  nxf.Inverse().Transpose();
  for (unsigned k = 0; k < node->mNumMeshes; ++k) {
    const aiMesh* am = scene->mMeshes[node->mMeshes[k]];
    Model::Part part;
    part.materialSlot = static_cast<int>(am->mMaterialIndex);
    TriangleMesh& mesh = part.mesh;
    mesh.positions.reserve(am->mNumVertices);
    for (unsigned i = 0; i < am->mNumVertices; ++i) {
      const aiVector3D p = xf * am->mVertices[i];
      mesh.positions.emplace_back(p.x, p.y, p.z);
    }
    if (am->HasNormals()) {
      for (unsigned i = 0; i < am->mNumVertices; ++i) {
        aiVector3D n = nxf * am->mNormals[i];
        const float len = n.Length();
        mesh.normals.emplace_back(len > 0 ? Vec3f(n.x / len, n.y / len, n.z / len) : Vec3f(0, 0, 0));
      }
    }
    if (am->HasTextureCoords(0))
      for (unsigned i = 0; i < am->mNumVertices; ++i) mesh.uvs.emplace_back(am->mTextureCoords[0][i].x, am->mTextureCoords[0][i].y);
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      // Fan triangulation of polygons (CAD exports have convex faces); lines/points are skipped.
      for (unsigned k = 2; k < face.mNumIndices; ++k) mesh.triangles.push_back({face.mIndices[0], face.mIndices[k - 1], face.mIndices[k]});
    }
    if (am->HasVertexColors(0)) {
      model.vertexColors = true;
      mesh.colors.reserve(am->mNumVertices);
      for (unsigned i = 0; i < am->mNumVertices; ++i) {
        const aiColor4D& c = am->mColors[0][i];
        mesh.colors.emplace_back(c.r, c.g, c.b);  // checked (finite, in [0, 1]) by validateModel
      }
    }
    model.parts.push_back(std::move(part));
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) collect(scene, node->mChildren[c], xf, model);
}

Model loadWithAssimp(const fs::path& file) {
  Assimp::Importer importer;
  // Only validation: FindDegenerates/FindInvalidData/JoinIdenticalVertices would hide broken
  // input (JoinIdenticalVertices silently drops NaN vertices), and we report those problems
  // ourselves. No Triangulate/SortByPType either: in Debian 12's assimp 5.2.5 they abort on
  // PLYs with faces of the wrong size (ai_assert, bus error); we fan-triangulate instead.
  const unsigned flags = aiProcess_ValidateDataStructure;
  const aiScene* scene = importer.ReadFile(file.string(), flags);
  if (!scene || !scene->mRootNode)
    throw InputError(file.string() + ": cannot read mesh: " + importer.GetErrorString());
  Model model;
  model.source = file.string();
  for (unsigned i = 0; i < scene->mNumMaterials; ++i)
    model.materials.push_back(convertMaterial(scene->mMaterials[i], file.parent_path(), static_cast<int>(i)));
  collect(scene, scene->mRootNode, aiMatrix4x4(), model);
  // A PLY states no material, only an optional texture (comment TextureFile): assimp's material
  // for it is meaningful only with that texture, and its colour factor is 1.
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".ply") {
    bool textured = false;
    for (Material& m : model.materials) {
      textured = textured || !m.baseColorTexture.empty();
      m.baseColor = Vec3f::Ones();
      m.fileRoughness = m.fileMetallic = false;
    }
    if (!textured) {
      model.materials.clear();
      for (auto& p : model.parts) p.materialSlot = -1;
    }
  }
  // Assimp always adds a default material; a slot is meaningful only if the file defined one.
  if (scene->mNumMaterials == 1 && !model.materials.empty() && model.materials[0].name == AI_DEFAULT_MATERIAL_NAME) {
    model.materials.clear();
    for (auto& p : model.parts) p.materialSlot = -1;
  }
  return model;
}

}  // namespace binsynth
