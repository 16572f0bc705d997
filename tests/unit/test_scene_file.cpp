#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "config/material_library.h"
#include "config/render_config.h"
#include "config/scene_file.h"
#include "core/error.h"
#include "temp_dir.h"

namespace binsynth {
using test::TempDir;

namespace {

const char* kCamera = R"(camera:
  resolution: [64, 48]
  intrinsics: {fx: 60, fy: 60, cx: 31.5, cy: 23.5}
  pose: {look_at: {eye: [0, 0, 300], target: [0, 0, 0], up: [0, 1, 0]}}
)";

Scene load(const std::filesystem::path& p) {
  SceneFileOptions o;
  o.materialDirs.push_back(defaultMaterialsDir());
  return loadSceneFile(p, o);
}

// The `render:` mapping of a scene file, from YAML text.
PathTracerSettings parseRender(const std::string& yaml) { return parseRenderSettings(YamlNode::loadString(yaml, "r.yaml")); }

// Loads and expects an InputError whose message contains every fragment.
void expectError(const std::filesystem::path& p, std::initializer_list<std::string> fragments) {
  try {
    load(p);
    FAIL() << "expected an error for " << p;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const auto& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "missing '" << f << "' in: " << msg;
  }
}

const char* kPly = R"(ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
element face 4
property list uchar int vertex_indices
end_header
0 0 0
1 0 0
0 1 0
0 0 1
3 0 2 1
3 0 1 3
3 0 3 2
3 1 2 3
)";

}  // namespace

TEST(SceneFile, LoadsCameraObjectsMaterialsAndLights) {
  TempDir d;
  d.write("tet.ply", kPly);
  const auto p = d.write("s.yaml", std::string(kCamera) + R"(materials:
  shiny: {preset: grey_abs, roughness: 0.1}
objects:
  - {name: a, mesh: tet.ply, units: m, material: shiny, obj_id: 3, pose: {t: [1, 2, 3], euler_xyz_deg: [0, 0, 90]}}
  - {name: b, mesh: tet.ply, units: m}
  - {name: c, mesh: tet.ply, units: mm}
  - {name: floor, primitive: {type: plane, size: [100, 100]}}
lights:
  - {type: point, position: [0, 0, 500], intensity: 2, temperature_k: 5000}
  - {type: environment, color: [0.2, 0.2, 0.2]}
)");
  const Scene s = load(p);
  EXPECT_EQ(s.camera.intrinsics.width, 64);
  EXPECT_DOUBLE_EQ(s.camera.intrinsics.cx, 31.5);
  // Camera 300 mm above the origin looking down: the origin is at camera z = 300.
  EXPECT_NEAR((s.camera.camFromWorld() * Vec3d::Zero()).z(), 300.0, 1e-9);
  ASSERT_EQ(s.instances.size(), 4u);
  EXPECT_EQ(s.instances[0].modelIndex, s.instances[1].modelIndex) << "same file and units: loaded once, instanced";
  EXPECT_NE(s.instances[0].modelIndex, s.instances[2].modelIndex);
  EXPECT_NEAR(s.models[s.instances[0].modelIndex]->bounds().size().x(), 1000.0, 1e-3) << "metres converted to mm";
  EXPECT_NEAR(s.models[s.instances[2].modelIndex]->bounds().size().x(), 1.0, 1e-6);
  EXPECT_EQ(s.instances[0].objId, 3);
  EXPECT_NEAR(s.instances[0].worldFromModel.translation().y(), 2.0, 1e-12);
  EXPECT_NEAR((s.instances[0].worldFromModel.linear() * Vec3d::UnitX()).y(), 1.0, 1e-12);
  const Material& shiny = s.materials[s.instances[0].partMaterials[0]];
  EXPECT_FLOAT_EQ(shiny.roughness, 0.1f);
  EXPECT_FLOAT_EQ(shiny.ior, 1.54f) << "other parameters come from the preset";
  EXPECT_FALSE(s.instances[3].annotated) << "planes are background by default";
  EXPECT_EQ(s.lights.size(), 2u);
}

TEST(SceneFile, MalformedYamlNamesFileLineAndColumn) {
  TempDir d;
  const auto p = d.write("bad.yaml", std::string(kCamera) + "objects:\n  - {name: a, primitive: {type: box, size: [1, 2, 3]}\n");
  expectError(p, {"bad.yaml:7:1:", "YAML syntax error", "end of map flow not found"});
}

TEST(SceneFile, UnknownKeyIsRejectedByName) {
  TempDir d;
  const auto p = d.write("s.yaml", std::string(kCamera) + "objects:\n  - {name: a, primitive: {type: box, size: [1, 2, 3]}, colour: red}\n");
  expectError(p, {"s.yaml:6:", "unknown key 'colour'", "objects[0].colour"});
  const auto p2 = d.write("t.yaml", std::string(kCamera) + "objets: []\n");
  expectError(p2, {"unknown key 'objets'", "allowed here"});
}

TEST(SceneFile, MissingMeshFile) {
  TempDir d;
  const auto p = d.write("s.yaml", std::string(kCamera) + "objects:\n  - {mesh: nothere.ply}\n");
  expectError(p, {"s.yaml:6:", "objects[0].mesh", "nothere.ply", "not found"});
}

TEST(SceneFile, UnknownMaterialListsPresets) {
  TempDir d;
  const auto p = d.write("s.yaml", std::string(kCamera) + "objects:\n  - {primitive: {type: box, size: [1, 1, 1]}, material: unobtanium}\n");
  expectError(p, {"objects[0].material", "unknown material 'unobtanium'", "grey_abs"});
}

TEST(SceneFile, BrokenMeshesAreReported) {
  TempDir d;
  // Binary PLY: a NaN coordinate survives parsing bit for bit (ASCII "nan" is read as 0 by assimp).
  std::string nan = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
  const float verts[12] = {0, 0, 0, std::nanf(""), 0, 0, 0, 1, 0, 0, 0, 1};
  nan.append(reinterpret_cast<const char*>(verts), sizeof(verts));
  for (std::array<int, 3> f : {std::array<int, 3>{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}) {
    nan.push_back(3);
    nan.append(reinterpret_cast<const char*>(f.data()), 12);
  }
  d.write("nan.ply", nan);
  expectError(d.write("a.yaml", std::string(kCamera) + "objects:\n  - {mesh: nan.ply}\n"), {"nan.ply", "NaN"});
  std::string degenerate = kPly;
  degenerate.replace(degenerate.find("3 1 2 3\n"), 8, "3 1 1 3\n");
  d.write("deg.ply", degenerate);
  expectError(d.write("b.yaml", std::string(kCamera) + "objects:\n  - {mesh: deg.ply}\n"), {"deg.ply", "degenerate", "repair: true"});
  // With repair the degenerate triangle is dropped.
  const Scene s = load(d.write("c.yaml", std::string(kCamera) + "objects:\n  - {mesh: deg.ply, repair: true}\n"));
  EXPECT_EQ(s.models[0]->triangleCount(), 3u);
  d.write("empty.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n");
  expectError(d.write("e.yaml", std::string(kCamera) + "objects:\n  - {mesh: empty.ply}\n"), {"empty.ply"});
  d.write("garbage.ply", "this is not a mesh\n");
  expectError(d.write("f.yaml", std::string(kCamera) + "objects:\n  - {mesh: garbage.ply}\n"), {"garbage.ply", "cannot read mesh"});
}

TEST(SceneFile, ImpossibleCameras) {
  TempDir d;
  auto scene = [](const std::string& cam) {
    return cam + "  pose: {look_at: {eye: [0, 0, 300], target: [0, 0, 0], up: [0, 1, 0]}}\nobjects:\n  - {primitive: {type: box, size: [1, 1, 1]}}\n";
  };
  expectError(d.write("a.yaml", scene("camera:\n  resolution: [0, 48]\n  intrinsics: {fx: 60, fy: 60, cx: 1, cy: 1}\n")),
              {"camera.resolution", "image size must be positive"});
  expectError(d.write("b.yaml", scene("camera:\n  resolution: [64, 48]\n  intrinsics: {fx: 0, fy: 60, cx: 1, cy: 1}\n")),
              {"camera.intrinsics.fx", "must be > 0"});
  expectError(d.write("c.yaml", scene("camera:\n  resolution: [64, 48]\n  intrinsics: {fx: -5, fy: 60, cx: 1, cy: 1}\n")),
              {"c.yaml:3:", "fx"});
  expectError(d.write("d.yaml", scene("camera:\n  resolution: [64, 48]\n  fov_deg: 60\n  intrinsics: {fx: 5, fy: 60, cx: 1, cy: 1}\n")),
              {"exactly one of"});
  expectError(d.write("e.yaml", "camera:\n  resolution: [64, 48]\n  fov_deg: 60\n  pose: {look_at: {eye: [0, 0, 300], target: [0, 0, 0], up: [0, 0, 1]}}\nobjects:\n  - {primitive: {type: box, size: [1, 1, 1]}}\n"),
              {"camera.pose.look_at", "parallel"});
}

TEST(SceneFile, BadLightsAndPoses) {
  TempDir d;
  const std::string base = std::string(kCamera) + "objects:\n  - {primitive: {type: box, size: [1, 1, 1]}}\n";
  expectError(d.write("a.yaml", base + "lights:\n  - {type: point, position: [0, 0, 1], intensity: -3}\n"), {"lights[0].intensity", ">= 0"});
  expectError(d.write("b.yaml", base + "lights:\n  - {type: laser, position: [0, 0, 1]}\n"), {"unknown light type 'laser'"});
  expectError(d.write("c.yaml", base + "lights:\n  - {type: environment, map: missing.exr}\n"), {"lights[0].map", "not found"});
  expectError(d.write("e.yaml", std::string(kCamera) + "objects:\n  - {primitive: {type: box, size: [1, 1, 1]}, pose: {R: [1, 0, 0, 0, 1, 0, 0, 0, 2]}}\n"),
              {"objects[0].pose.R", "not a rotation"});
}

TEST(SceneFile, TheDenoisersPerSppSampleCountIsReadAndRecordedWhereItCounts) {
  const PathTracerSettings s = parseRender("{spp: 16, denoise: {color_sigma_samples: 12, color_sigma_samples_per_spp: 3}}");
  EXPECT_EQ(s.denoise.colorSigmaSamples, 12);
  EXPECT_EQ(s.denoise.colorSigmaSamplesPerSpp, 3);
  EXPECT_EQ(renderRecord(s)["denoise"]["color_sigma_samples_per_spp"], 3);
  // Where 2 x spp does not exceed color_sigma_samples (16) it changes nothing, and the record
  // leaves it out (the presets' 3-spp records).
  PathTracerSettings few = parseRender("{spp: 3, denoise: true}");
  EXPECT_FALSE(renderRecord(few)["denoise"].contains("color_sigma_samples_per_spp"));
  EXPECT_EQ(renderRecord(few)["denoise"]["color_sigma_samples"], 16);
  few.spp = 8;
  EXPECT_FALSE(renderRecord(few)["denoise"].contains("color_sigma_samples_per_spp"));
  few.spp = 9;
  EXPECT_EQ(renderRecord(few)["denoise"]["color_sigma_samples_per_spp"], 2);
}

TEST(SceneFile, TheDenoisersPlaneFitsAreReadAndRecorded) {
  const PathTracerSettings s = parseRender("{spp: 3, denoise: {first_order_passes: 1, first_order_max_inflation: 2.5}}");
  EXPECT_EQ(s.denoise.firstOrderPasses, 1);
  EXPECT_EQ(s.denoise.firstOrderMaxInflation, 2.5);
  EXPECT_EQ(renderRecord(s)["denoise"]["first_order_passes"], 1);
  EXPECT_EQ(renderRecord(s)["denoise"]["first_order_max_inflation"], 2.5);
  const PathTracerSettings d = parseRender("{spp: 3, denoise: true}");
  EXPECT_EQ(renderRecord(d)["denoise"]["first_order_passes"], 2);
  EXPECT_EQ(renderRecord(d)["denoise"]["first_order_max_inflation"], 4);
}

}  // namespace binsynth
