#include <gtest/gtest.h>

#include <cstring>

#include "assets/mesh_check.h"
#include "assets/model_loader.h"
#include "assets/primitives.h"
#include "core/error.h"
#include "temp_dir.h"

namespace binsynth {
using test::TempDir;

namespace {
std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const uint32_t v = (uint8_t(in[i]) << 16) | (uint8_t(in[i + 1]) << 8) | uint8_t(in[i + 2]);
    for (int k = 3; k >= 0; --k) out.push_back(t[(v >> (6 * k)) & 63]);
  }
  if (i < in.size()) {
    uint32_t v = uint8_t(in[i]) << 16;
    if (i + 1 < in.size()) v |= uint8_t(in[i + 1]) << 8;
    out.push_back(t[(v >> 18) & 63]);
    out.push_back(t[(v >> 12) & 63]);
    out.push_back(i + 1 < in.size() ? t[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}
}  // namespace

TEST(Assets, ObjPolygonsAreTriangulated) {
  TempDir d;
  const auto p = d.write("q.obj", "v 0 0 0\nv 10 0 0\nv 10 10 0\nv 0 10 0\nf 1 2 3 4\n");
  const Model m = loadModel(p, {});
  ASSERT_EQ(m.parts.size(), 1u);
  EXPECT_EQ(m.parts[0].mesh.triangleCount(), 2u);
  EXPECT_EQ(m.parts[0].mesh.normals.size(), m.parts[0].mesh.positions.size()) << "normals are computed when missing";
  EXPECT_NEAR(std::abs(m.parts[0].mesh.normals[0].z()), 1.0f, 1e-6);
}

TEST(Assets, StlInCentimetres) {
  TempDir d;
  const auto p = d.write("t.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
  ModelLoadOptions o;
  o.units = LengthUnit::Centimetre;
  const Model m = loadModel(p, o);
  EXPECT_NEAR(m.bounds().size().x(), 10.0, 1e-6);
}

TEST(Assets, GltfHierarchyMaterialsAndUnits) {
  TempDir d;
  std::string buf;
  const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const uint16_t idx[3] = {0, 1, 2};
  buf.append(reinterpret_cast<const char*>(pos), sizeof(pos));
  buf.append(reinterpret_cast<const char*>(idx), sizeof(idx));
  buf.append(2, '\0');
  d.write("tex.png", "not decoded at load time");
  const std::string gltf = R"({
    "asset": {"version": "2.0"},
    "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"translation": [1, 0, 0], "children": [1]}, {"scale": [2, 2, 2], "mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
    "materials": [{"name": "red", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.1, 0.1, 1], "metallicFactor": 0.25,
                   "roughnessFactor": 0.7, "baseColorTexture": {"index": 0}}}],
    "textures": [{"source": 0}], "images": [{"uri": "tex.png"}],
    "buffers": [{"byteLength": 44, "uri": "data:application/octet-stream;base64,)" + base64(buf) + R"("}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                  {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]
  })";
  const auto p = d.write("m.gltf", gltf);
  ModelLoadOptions o;
  o.units = defaultUnitFor(p);
  EXPECT_EQ(o.units, LengthUnit::Metre);
  const Model m = loadModel(p, o);
  ASSERT_EQ(m.parts.size(), 1u);
  // Child scale 2 then parent translation 1 m, in mm.
  EXPECT_NEAR(m.parts[0].mesh.positions[0].x(), 1000.0f, 1e-3);
  EXPECT_NEAR(m.parts[0].mesh.positions[1].x(), 3000.0f, 1e-3);
  EXPECT_NEAR(m.parts[0].mesh.positions[2].y(), 2000.0f, 1e-3);
  ASSERT_EQ(m.materials.size(), 1u);
  EXPECT_FLOAT_EQ(m.materials[0].baseColor.x(), 0.8f);
  EXPECT_FLOAT_EQ(m.materials[0].metallic, 0.25f);
  EXPECT_FLOAT_EQ(m.materials[0].roughness, 0.7f);
  EXPECT_EQ(std::filesystem::path(m.materials[0].baseColorTexture).filename(), "tex.png");
  EXPECT_EQ(m.parts[0].materialSlot, 0);
}

TEST(Assets, BrokenGltfIsAnError) {
  TempDir d;
  const auto p = d.write("bad.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [{\"mesh\": 5}]}");
  EXPECT_THROW(loadModel(p, {LengthUnit::Metre, false}), InputError);
}

TEST(Assets, MeshCheckCountsProblems) {
  TriangleMesh m = makeBox({1, 1, 1});
  EXPECT_FALSE(checkMesh(m).fatal());
  m.triangles.push_back({0, 0, 1});
  m.triangles.push_back({0, 1, 999});
  m.positions[5].x() = std::numeric_limits<float>::infinity();
  const MeshReport r = checkMesh(m);
  EXPECT_EQ(r.degenerateTriangles, 1u);
  EXPECT_EQ(r.outOfRangeTriangles, 1u);
  EXPECT_EQ(r.nonFiniteVertices, 1u);
  EXPECT_TRUE(r.fatal());
}

}  // namespace binsynth
