// binsynth's path tracer against Blender Cycles on the same scenes, side by side in one run, at
// equal quality. A pile is dropped by binsynth's physics; the scene (meshes, poses, K,
// principled materials, lights, bounce limits) goes to Cycles through bench/cycles_render.py.
// First the radiometry check (each light alone on diffuse materials: the same mean in both).
// Per scene: the geometry check (Cycles' object-index pass against binsynth's visible ids),
// seconds and PSNR against each renderer's own reference at 16/32/64/128 spp, and the
// equal-noise time ratio: the time each renderer needs for the PSNR Cycles has at 50 spp.
// Usage: bench_vs_cycles PART.ply OUT_DIR [--blender PATH] [--script cycles_render.py]
//        [--ref-spp 2048] [--scenes const_env,hdr_multi,metal] [--denoise | --denoise-only [--spp 16,32] | --tune [--spp a,b]]
//        [--edge-samples N] [--reuse-ref] [--seed N]
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "assets/model_loader.h"
#include "core/heap_reuse.h"
#include "image/image_io.h"
#include "assets/appearance.h"
#include "jobs/pile_scene.h"
#include "physics/bin_drop.h"
#include "physics/collision_geometry.h"
#include "physics/part_surface.h"
#include "render/denoiser.h"
#include "render/embree_scene.h"
#include "render/ground_truth.h"
#include "render/light_set.h"
#include "render/path_tracer.h"
#include "render/texture.h"
#include "window_psnr.h"

using namespace binsynth;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const std::vector<int> kSweep{16, 32, 64, 128};
// Denoised binsynth reaches Cycles' 50-spp PSNR below 16 spp: its own, lower sweep.
const std::vector<int> kDenoisedSweep{1, 2, 3, 4, 8, 16, 32};

struct Options {
  std::string part, out, blender = "blender", script;
  int refSpp = 2048;
  std::vector<std::string> scenes{"const_env", "hdr_multi", "metal"};
  bool denoise = false;
  bool denoiseOnly = false;  // binsynth alone: raw and denoised against its reference (no Blender)
  bool tune = false;                   // denoiser parameter grid (binsynth alone) at each of tuneSpp (--spp a,b)
  std::vector<int> tuneSpp{16};
  bool reuseRef = false;               // --denoise-only, --tune: read OUT_DIR's reference of an earlier run
  uint64_t seed = 1;                   // --denoise-only: the seed of the raw and denoised renders (--seed N)
  int edgeSamples = DenoiseSettings{}.edgeSamples;  // denoised runs: samples per spp at instance edges
  std::vector<int> onlySweep = kSweep;  // --denoise-only: the sample counts (--spp a,b,...)
};

// What one renderer produced at one spp: seconds (scene build + render) and the image.
struct Run {
  int spp = 0;
  double seconds = 0, denoiseSeconds = 0;
  double meanSpp = 0;  // denoised runs: samples per pixel with the instance edges' extra ones
  ImageF image;
};

struct BenchScene {
  std::string name, description;
  Scene scene;
  PathTracerSettings settings;
  int window[4] = {0, 0, 0, 0};  // x0, y0, w, h
};

json matrixJson(const Eigen::Matrix4d& m) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

json vecJson(const Vec3d& v) { return {v.x(), v.y(), v.z()}; }

// Texture coordinates per triangle corner, as the path tracer computes them at a hit (a box
// projection is linear over a triangle: its corners' values interpolate to the hit's).
json cornerUvs(const TriangleMesh& mesh, const Material& m) {
  json uvs = json::array();
  for (const auto& t : mesh.triangles) {
    const Vec3d p0 = mesh.positions[t[0]].cast<double>(), p1 = mesh.positions[t[1]].cast<double>(), p2 = mesh.positions[t[2]].cast<double>();
    const Vec3d ng = (p1 - p0).cross(p2 - p0);
    for (int k = 0; k < 3; ++k) {
      Vec3d tangent;
      const Vec2d uv = m.projectionTileMm > 0 ? boxProjection(m, mesh.positions[t[k]].cast<double>(), ng, tangent)
                                              : Vec2d(mesh.uvs.at(t[k]).cast<double>().cwiseProduct(m.uvScale.cast<double>()));
      uvs.insert(uvs.end(), {uv.x(), uv.y()});
    }
  }
  return uvs;
}

// The scene as cycles_render.py reads it (mm, OpenCV camera; the script converts).
json exportScene(const BenchScene& b) {
  const Scene& s = b.scene;
  const PinholeIntrinsics& k = s.camera.intrinsics;
  json j;
  j["camera"] = {{"width", k.width}, {"height", k.height}, {"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy},
                 {"world_from_cam", matrixJson(s.camera.worldFromCam.matrix())}};
  j["window"] = {b.window[0], b.window[1], b.window[2], b.window[3]};
  j["render"] = {{"max_bounces", b.settings.maxBounces}, {"diffuse_bounces", b.settings.maxDiffuseBounces},
                 {"glossy_bounces", b.settings.maxGlossyBounces}, {"filter_width", b.settings.filterWidth}, {"threads", 2}};
  for (const Material& m : s.materials) {
    const double f0 = std::pow((m.ior - 1) / (m.ior + 1), 2);  // Blender's principled: F0 = 0.08 specular
    if (!m.normalTexture.empty() || !m.roughnessTexture.empty() || !m.metallicTexture.empty() || m.baseColorImage)
      throw std::runtime_error("cycles_render.py takes base-colour textures and vertex colours only: material " + m.name);
    j["materials"].push_back({{"name", m.name}, {"base_color", vecJson(m.baseColor.cast<double>())}, {"metallic", m.metallic},
                              {"roughness", m.roughness}, {"blender_specular", std::min(1.0, m.specular * f0 / 0.08)},
                              {"texture", m.baseColorTexture}, {"vertex_colors", m.vertexColors}});
  }
  for (size_t mi = 0; mi < s.models.size(); ++mi) {
    const Model& model = *s.models[mi];
    // The material each part wears on the model's first instance (UVs of a box projection
    // depend on it; the textured scene gives all instances of a model the same materials).
    const auto first = std::find_if(s.instances.begin(), s.instances.end(), [&](const Instance& i) { return i.modelIndex == static_cast<int>(mi); });
    json parts = json::array();
    for (size_t pi = 0; pi < model.parts.size(); ++pi) {
      const TriangleMesh& mesh = model.parts[pi].mesh;
      json jp = {{"positions", json::array()}, {"normals", json::array()}, {"triangles", json::array()}};
      for (const Vec3f& v : mesh.positions) jp["positions"].insert(jp["positions"].end(), {v.x(), v.y(), v.z()});
      for (const Vec3f& n : mesh.normals) jp["normals"].insert(jp["normals"].end(), {n.x(), n.y(), n.z()});
      for (const auto& t : mesh.triangles) jp["triangles"].insert(jp["triangles"].end(), {t[0], t[1], t[2]});
      const Material* mat = first == s.instances.end() ? nullptr : &s.materials[static_cast<size_t>(first->partMaterials[pi])];
      if (mat && !mat->baseColorTexture.empty()) jp["uvs"] = cornerUvs(mesh, *mat);
      if (mat && mat->vertexColors) {
        jp["colors"] = json::array();
        for (const Vec3f& c : mesh.linearColors) jp["colors"].insert(jp["colors"].end(), {c.x(), c.y(), c.z()});
      }
      parts.push_back(jp);
    }
    j["models"].push_back(parts);
  }
  for (const Instance& inst : s.instances)
    j["instances"].push_back({{"model", inst.modelIndex}, {"materials", inst.partMaterials}, {"world_from_model", matrixJson(inst.worldFromModel.matrix())}});
  for (const Light& l : s.lights) {
    static const std::map<LightType, const char*> names{{LightType::Point, "point"}, {LightType::Spot, "spot"}, {LightType::Rect, "rect"},
                                                        {LightType::Sphere, "sphere"}, {LightType::Environment, "environment"}};
    j["lights"].push_back({{"type", names.at(l.type)}, {"position", vecJson(l.position)}, {"direction", vecJson(l.direction)},
                           {"u_axis", vecJson(l.uAxis)}, {"size", {l.size.x(), l.size.y()}}, {"radius", l.radius},
                           {"color", vecJson(l.color.cast<double>())}, {"intensity", l.intensity}, {"map", l.envMap}});
  }
  return j;
}

// A synthetic HDR sky (equirectangular, binsynth's convention: row 0 = zenith): a gradient, a
// dim ground, a small sun of high radiance and a bright window, so that importance sampling
// of the map matters.
std::string writeSkyMap(const fs::path& dir) {
  const int W = 256, H = 128;
  ImageF img(W, H, 3);
  const double kPi = 3.14159265358979323846;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const double theta = kPi * (y + 0.5) / H, phi = 2 * kPi * (x + 0.5) / W;
      const Vec3d d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      Vec3d c = d.z() > 0 ? Vec3d(0.25, 0.35, 0.6) * (1 - 0.5 * d.z()) + Vec3d(0.2, 0.2, 0.2) : Vec3d(0.08, 0.07, 0.06);
      const Vec3d sun = Vec3d(0.5, 0.3, 0.81).normalized();
      if (d.dot(sun) > std::cos(4 * kPi / 180)) c = Vec3d(300, 280, 250);
      if (std::abs(phi - 4.0) < 0.3 && theta > 0.9 && theta < 1.3) c = Vec3d(6, 6, 6);
      for (int ch = 0; ch < 3; ++ch) img.at(x, y, ch) = float(c[ch]);
    }
  const fs::path file = dir / "sky.exr";
  writeExr(file, img);
  return fs::absolute(file).string();
}

// The settled pile all scenes share: 30 plates dropped by binsynth's physics.
std::vector<Rigid3d> dropPile(const PartConfig& part, const BinSpec& bin) {
  PartPhysics phys;
  phys.surface = makePartSurface(*part.model);
  phys.geometry = buildCollisionGeometry(*part.model, *phys.surface, CollisionMethod::Auto, DecompositionParams{}, {});
  DropSpec spec;
  spec.count = 30;
  spec.seed = 7;
  return dropParts(phys, bin, spec).worldFromModel;
}

// An 8-bit sRGB texture file of squares or stripes (two colours), for the textured scene.
std::string writePattern(const fs::path& file, int size, int square, bool stripes, const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  ImageU8 img(size, size, 3);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const bool first = stripes ? (x / square) % 2 == 0 : (x / square + y / square) % 2 == 0;
      for (int c = 0; c < 3; ++c) img.at(x, y, c) = static_cast<uint8_t>(first ? a[c] : b[c]);
    }
  writePng(file, img);
  return fs::absolute(file).string();
}

// The textured scene's two part types, both of the benchmark's part geometry: one with vertex
// colours (bands across x, sRGB values as a PLY stores them), one with planar UVs over its
// top view and a checker base-colour texture.
std::vector<PileModel> texturedTypes(const PartConfig& part, const Material& preset, const fs::path& out) {
  Model coloured = *part.model, textured = *part.model;
  for (Model::Part& p : coloured.parts) {
    TriangleMesh& m = p.mesh;
    m.colors.clear(), m.linearColors.clear();
    for (const Vec3f& v : m.positions) {
      const float t = 0.5f + 0.5f * std::sin(v.x() / 4.0f);
      const Vec3f c = (1 - t) * Vec3f(0.85f, 0.15f, 0.10f) + t * Vec3f(0.95f, 0.85f, 0.20f);
      m.colors.push_back(c);
      m.linearColors.emplace_back(srgbToLinear(c.x()), srgbToLinear(c.y()), srgbToLinear(c.z()));
    }
  }
  coloured.vertexColors = true;
  Eigen::AlignedBox3f box;
  for (const Model::Part& p : textured.parts)
    for (const Vec3f& v : p.mesh.positions) box.extend(v);
  for (Model::Part& p : textured.parts) {
    p.mesh.uvs.clear();
    for (const Vec3f& v : p.mesh.positions)
      p.mesh.uvs.emplace_back((v.x() - box.min().x()) / box.sizes().x(), (v.y() - box.min().y()) / box.sizes().y());
    p.materialSlot = 0;
  }
  Material file;
  file.name = "checker";
  file.baseColor = Vec3f::Ones();
  file.baseColorTexture = writePattern(out / "part_checker.png", 64, 8, false, {40, 110, 220}, {235, 230, 220});
  textured.materials = {file};
  auto type = [&](Model m, int id) {
    auto model = std::make_shared<const Model>(std::move(m));
    return PileModel{model, id, preset, partMaterials(*model, preset, FileAppearance::Use)};
  };
  return {type(std::move(coloured), 1), type(std::move(textured), 2)};
}

BenchScene makeBenchScene(const std::string& name, const PartConfig& part, const BinSpec& bin, const std::vector<Rigid3d>& poses,
                          const fs::path& out) {
  BenchScene b;
  b.name = name;
  Material partM, binM, floorM;
  partM.name = "part", binM.name = "bin", floorM.name = "floor";
  partM.baseColor = Vec3f(0.3f, 0.3f, 0.31f), partM.roughness = 0.45f;
  binM.baseColor = Vec3f(0.03f, 0.12f, 0.42f), binM.roughness = 0.6f;
  floorM.baseColor = Vec3f(0.5f, 0.5f, 0.5f), floorM.roughness = 0.8f;
  b.settings.maxBounces = 3;
  b.settings.maxDiffuseBounces = 3;
  b.settings.maxGlossyBounces = 0;
  Light env;
  env.type = LightType::Environment;
  env.intensity = 0.3;
  std::vector<Light> lights{downwardRectLight(Vec3d(60, -40, 700), Vec2d(300, 300), 6), env};
  if (name == "const_env") {
    b.description = "rect light + constant environment, 3 bounces, 0 glossy";
  } else if (name == "hdr_multi") {
    b.description = "2 rect lights + sphere light + HDR sky map (sun, window), 3 bounces, 0 glossy";
    Light sphere;
    sphere.type = LightType::Sphere;
    sphere.position = Vec3d(-250, 150, 450);
    sphere.radius = 25;
    sphere.intensity = 40;
    sphere.color = Vec3f(1.0f, 0.85f, 0.7f);
    Light sky;
    sky.type = LightType::Environment;
    sky.envMap = writeSkyMap(out);
    sky.intensity = 0.5;
    lights = {downwardRectLight(Vec3d(150, -100, 600), Vec2d(150, 100), 10), downwardRectLight(Vec3d(-200, 80, 800), Vec2d(400, 60), 4), sphere, sky};
  } else if (name == "metal") {
    b.description = "metallic parts (roughness 0.3) in a glossy bin, rect light + constant environment, 3 bounces, 3 glossy";
    partM.baseColor = Vec3f(0.62f, 0.62f, 0.64f), partM.metallic = 1.0f, partM.roughness = 0.3f;
    binM.roughness = 0.25f;
    b.settings.maxGlossyBounces = 3;
  } else if (name == "textured") {
    b.description = "vertex-coloured and UV-textured parts (alternating) in a box-projected striped bin on a checker floor, rect light + constant environment, 3 bounces, 0 glossy";
    binM.baseColor = Vec3f::Ones(), floorM.baseColor = Vec3f::Ones();
    binM.baseColorTexture = writePattern(out / "bin_stripes.png", 128, 16, true, {30, 70, 160}, {170, 180, 190});
    binM.projectionTileMm = 40, binM.uvRotationCos = std::cos(0.3), binM.uvRotationSin = std::sin(0.3);
    floorM.baseColorTexture = writePattern(out / "floor_checker.png", 128, 32, false, {90, 90, 90}, {200, 200, 200});
    floorM.projectionTileMm = 120;
  } else {
    throw std::runtime_error("unknown scene " + name);
  }
  if (name == "textured") {
    std::vector<PlacedPart> placed;
    for (size_t i = 0; i < poses.size(); ++i) placed.push_back({static_cast<int>(i % 2), poses[i]});
    b.scene = buildPileScene(texturedTypes(part, partM, out), placed, bin, binM, floorM, overheadCamera(bin, 640, 480, 300));
  } else {
    b.scene = buildPileScene({part.model, part.objId, partM, partMaterials(*part.model, partM, FileAppearance::Use)}, poses, bin, binM, floorM, overheadCamera(bin, 640, 480, 300));
  }
  b.scene.lights = lights;
  b.window[0] = 240, b.window[1] = 180, b.window[2] = 160, b.window[3] = 120;
  return b;
}

Run renderBinsynth(const BenchScene& b, int spp, uint64_t seed, bool window, bool denoise, GroundTruth* gtOut = nullptr) {
  Run run;
  run.spp = spp;
  EmbreeDevice device;
  GroundTruth ids;  // the labels every dataset view computes anyway: outside the timing
  if (denoise) ids = renderGroundTruth(EmbreeScene(device, b.scene), GroundTruthOptions{false});
  const auto t0 = std::chrono::steady_clock::now();
  const EmbreeScene es(device, b.scene, BvhPrecision::Fast);
  const LightSet lights(b.scene.lights);
  const TextureCache tex(b.scene);
  PathTracerSettings st = b.settings;
  st.spp = spp;
  st.seed = seed;
  if (window) st.windowX0 = b.window[0], st.windowY0 = b.window[1], st.windowW = b.window[2], st.windowH = b.window[3];
  if (denoise) {
    st.denoise.enabled = true;  // the tracer's part of it: extra samples at instance edges
    PixelFeatures features;
    features.layerIds = ids.instance;
    PathTracerStats stats;
    const ImageF noisy = renderPathTraced(es, lights, tex, st, &stats, &features);
    run.meanSpp = double(stats.samples) / (double(noisy.width) * noisy.height);
    const auto td = std::chrono::steady_clock::now();
    run.image = denoiseImage(noisy, features, ids.instance, st.denoise);
    run.denoiseSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - td).count();
  } else {
    run.image = renderPathTraced(es, lights, tex, st);
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (gtOut) {
    const EmbreeScene exact(device, b.scene);
    *gtOut = renderGroundTruth(exact, GroundTruthOptions{false});
  }
  return run;
}

Run renderCycles(const Options& o, const fs::path& sceneJson, const fs::path& exr, int spp, int seed, const std::string& flags) {
  std::ostringstream cmd;
  cmd << o.blender << " -b --factory-startup -noaudio -P " << o.script << " -- " << sceneJson << " " << exr << " " << spp << " --seed " << seed
      << " " << flags << " > " << exr.string() << ".log 2>&1";
  if (std::system(cmd.str().c_str()) != 0) throw std::runtime_error("blender failed, see " + exr.string() + ".log");
  Run run;
  run.spp = spp;
  run.seconds = json::parse(std::ifstream(exr.string() + ".json"))["seconds"];
  const ImageF rgba = readImageFloat(exr);
  run.image = ImageF(rgba.width, rgba.height, 3);
  for (int y = 0; y < rgba.height; ++y)
    for (int x = 0; x < rgba.width; ++x)
      for (int c = 0; c < 3; ++c) run.image.at(x, y, c) = rgba.at(x, y, c);
  return run;
}

// The offset of `win` inside `full` that matches it best (a border render that is off by a row
// would show here rather than as a PSNR that stops rising).
std::pair<int, int> bestWindowOffset(const ImageF& full, const ImageF& win, const int* w) {
  double best = 1e300;
  std::pair<int, int> at{0, 0};
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      double se = 0;
      for (int y = 0; y < win.height; ++y)
        for (int x = 0; x < win.width; ++x)
          for (int c = 0; c < 3; ++c) {
            const double e = srgbEncoded(full.at(std::clamp(x + w[0] + dx, 0, full.width - 1), std::clamp(y + w[1] + dy, 0, full.height - 1), c)) -
                             srgbEncoded(win.at(x, y, c));
            se += e * e;
          }
      if (se < best) best = se, at = {dx, dy};
    }
  return at;
}

double meanLinear(const ImageF& img) {
  double s = 0;
  for (float v : img.pixels) s += v;
  return s / img.pixels.size();
}

// Share of pixels where both renderers see the same instance (background = 0 on both); the
// pixels where they differ are white in `mismatch`.
double idAgreement(const GroundTruth& gt, const ImageF& cyclesIndex, double& partIou, ImageU8& mismatch) {
  mismatch = ImageU8(gt.width, gt.height, 1, 0);
  int64_t same = 0;
  std::map<int, std::array<int64_t, 2>> perId;  // id -> {intersection, union}
  for (int y = 0; y < gt.height; ++y)
    for (int x = 0; x < gt.width; ++x) {
      const int a = gt.instance[gt.index(x, y)] + 1, b = int(std::lround(cyclesIndex.at(x, y, 0)));
      same += a == b;
      if (a != b) mismatch.at(x, y) = 255;
      if (a > 0) perId[a][1]++;
      if (b > 0 && b != a) perId[b][1]++;
      if (a == b && a > 0) perId[a][0]++;
    }
  double sum = 0;
  int n = 0;
  for (const auto& [id, iu] : perId)
    if (id > 2) sum += double(iu[0]) / iu[1], ++n;  // parts only: ids 1, 2 are the bin and the floor
  partIou = n ? sum / n : 0;
  return double(same) / (double(gt.width) * gt.height);
}

// spp at which the PSNR curve (linear in log2 spp between points, extrapolated with the end
// segments' slopes) reaches `target`.
double sppForPsnr(const std::vector<int>& spp, const std::vector<double>& psnr, double target) {
  size_t i = 0;
  while (i + 2 < spp.size() && psnr[i + 1] < target) ++i;
  const double l0 = std::log2(spp[i]), l1 = std::log2(spp[i + 1]);
  const double slope = (psnr[i + 1] - psnr[i]) / (l1 - l0);
  return std::exp2(l0 + (target - psnr[i]) / std::max(1e-6, slope));
}

// Least-squares seconds = a + b spp over the sweep.
std::pair<double, double> fitTime(const std::vector<Run>& runs) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = double(runs.size());
  for (const Run& r : runs) sx += r.spp, sy += r.seconds, sxx += double(r.spp) * r.spp, sxy += r.spp * r.seconds;
  const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return {(sy - b * sx) / n, b};
}

ImageF crop(const ImageF& img, const int* w) {
  ImageF out(w[2], w[3], 3);
  for (int y = 0; y < w[3]; ++y)
    for (int x = 0; x < w[2]; ++x)
      for (int c = 0; c < 3; ++c) out.at(x, y, c) = img.at(x + w[0], y + w[1], c);
  return out;
}

void writeSideBySide(const fs::path& file, const ImageF& left, const ImageF& right) {
  ImageU8 out(left.width * 2 + 8, left.height, 3, 255);
  for (int y = 0; y < left.height; ++y)
    for (int x = 0; x < left.width; ++x)
      for (int c = 0; c < 3; ++c) {
        out.at(x, y, c) = linearToSrgb8(left.at(x, y, c));
        out.at(x + left.width + 8, y, c) = linearToSrgb8(right.at(x, y, c));
      }
  writePng(file, out);
}

// Raw and denoised binsynth against binsynth's reference, without Blender (to tune the denoiser).
void denoiseOnly(const Options& o, const BenchScene& b, const fs::path& dir) {
  // --reuse-ref: the reference of an earlier run into the same OUT_DIR (same part, same scene).
  const fs::path refFile = dir / ("binsynth_ref_" + std::to_string(o.refSpp) + ".exr");
  Run ref;
  if (o.reuseRef && fs::exists(refFile)) {
    ref.image = readImageFloat(refFile);
  } else {
    ref = renderBinsynth(b, o.refSpp, 12345, true, false);
    writeExr(refFile, ref.image);
  }
  if (o.tune) {
    EmbreeDevice device;
    const EmbreeScene es(device, b.scene, BvhPrecision::Fast);
    const GroundTruth gt = renderGroundTruth(EmbreeScene(device, b.scene), GroundTruthOptions{false});
    const LightSet lights(b.scene.lights);
    const TextureCache tex(b.scene);
    for (int spp : o.tuneSpp) {
      PathTracerSettings st = b.settings;
      st.spp = spp, st.seed = 1;
      st.denoise.enabled = true;  // the tracer's extra samples (--edge-samples), chosen with the default settings
      PixelFeatures f;
      if (!std::getenv("BENCH_NO_LAYERS")) f.layerIds = gt.instance;
      const ImageF noisy = renderPathTraced(es, lights, tex, st, nullptr, &f);
      std::printf("%d spp, before the filter: %.2f dB\n", spp, windowPsnr(noisy, ref.image, b.window));
      for (int firstOrder : {0, 1, 2, 3}) {
        DenoiseSettings d = st.denoise;
        d.firstOrderPasses = firstOrder;
        std::printf("%d spp first_order_passes %d: %.2f dB\n", spp, firstOrder, windowPsnr(denoiseImage(noisy, f, gt.instance, d), ref.image, b.window));
      }
      for (double samples : {0.0, 8.0, 16.0, 24.0, 32.0, 48.0, 64.0, 96.0, 128.0, 192.0})
        for (double color : {1.0, 1.3, 1.6, 2.5})
          for (int passes : {3, 4}) {
            DenoiseSettings d = st.denoise;
            // The sample count m itself (DenoiseSettings::colorSigma), whatever the spp.
            d.passes = passes, d.colorSigma = color, d.colorSigmaSamples = samples, d.colorSigmaSamplesPerSpp = 0;
            std::printf("%d spp color_sigma_samples %.0f color_sigma %.1f passes %d: %.2f dB\n", spp, samples, color, passes,
                        windowPsnr(denoiseImage(noisy, f, gt.instance, d), ref.image, b.window));
          }
    }
    return;
  }
  std::printf("\n== %s (binsynth only): %s; reference %d spp on the window\n%6s %12s %12s %12s %12s %12s %12s\n", b.name.c_str(), b.description.c_str(),
              o.refSpp, "spp", "raw_s", "raw_dB", "mean_spp", "denoised_s", "denoised_dB", "denoiser_s");
  for (int spp : o.onlySweep) {
    const Run raw = renderBinsynth(b, spp, o.seed, false, false), den = renderBinsynth(b, spp, o.seed, false, true);
    std::printf("%6d %12.2f %12.2f %12.1f %12.2f %12.2f %12.3f\n", spp, raw.seconds, windowPsnr(raw.image, ref.image, b.window), den.meanSpp,
                den.seconds, windowPsnr(den.image, ref.image, b.window), den.denoiseSeconds);
    writeExr(dir / ("binsynth_" + std::to_string(spp) + ".exr"), raw.image);
    writeExr(dir / ("denoised_" + std::to_string(spp) + ".exr"), den.image);
    if (spp == 16) {
      writeSideBySide(dir / "raw_vs_denoised_16spp.png", raw.image, den.image);
      writeSideBySide(dir / "denoised_16spp_vs_reference_window.png", crop(den.image, b.window), ref.image);
    }
  }
}

// The radiometry check: the benchmark pile with diffuse-only materials (no specular layer,
// roughness 0.5, where Blender's Disney diffuse is closest to a Lambertian one), lit by one of
// the benchmark's lights at a time. Both renderers must agree on the window's mean, whatever
// their noise: a wrong unit conversion in cycles_render.py shows here and not as a PSNR gap
// (Blender 3.4's area lamps were 4/pi too dim with P = pi L A; their radiance is P / (4 A)).
void radiometryCheck(const Options& o, const PartConfig& part, const BinSpec& bin, const std::vector<Rigid3d>& poses) {
  const BenchScene constEnv = makeBenchScene("const_env", part, bin, poses, o.out), multi = makeBenchScene("hdr_multi", part, bin, poses, o.out);
  const std::vector<std::pair<std::string, Light>> cases{{"rect", constEnv.scene.lights.at(0)}, {"constant_sky", constEnv.scene.lights.at(1)},
                                                          {"sphere", multi.scene.lights.at(2)}, {"sky_map", multi.scene.lights.at(3)}};
  constexpr int kSpp = 256;
  std::printf("\n== radiometry: the pile with diffuse materials, one light at a time, %d spp on the window; mean binsynth/Cycles (1 +- 0.03 expected)\n",
              kSpp);
  // Each case: its name, the scene it lights and the light.
  std::vector<std::tuple<std::string, const BenchScene*, Light>> runs;
  for (const auto& [name, light] : cases) runs.emplace_back(name, &constEnv, light);
  BenchScene textured;
  if (std::find(o.scenes.begin(), o.scenes.end(), "textured") != o.scenes.end()) {
    textured = makeBenchScene("textured", part, bin, poses, o.out);
    for (size_t i = 0; i < 2; ++i) runs.emplace_back("textured_" + cases[i].first, &textured, cases[i].second);  // rect, constant sky
  }
  for (const auto& [name, scene, light] : runs) {
    BenchScene b = *scene;
    b.name = "radiometry_" + name;
    for (Material& m : b.scene.materials) m.specular = 0, m.metallic = 0, m.roughness = 0.5f;
    b.scene.lights = {light};
    const fs::path dir = fs::path(o.out) / b.name;
    fs::create_directories(dir);
    std::ofstream(dir / "scene.json") << exportScene(b).dump();
    const Run rb = renderBinsynth(b, kSpp, 7, true, false), rc = renderCycles(o, dir / "scene.json", dir / "cycles.exr", kSpp, 7, "--window");
    writeExr(dir / "binsynth.exr", rb.image);
    const double ratio = meanLinear(rb.image) / meanLinear(rc.image);
    std::printf("%-14s %.4f%s\n", name.c_str(), ratio, std::abs(ratio - 1) <= 0.03 ? "" : "  ** THE RENDERERS DISAGREE **");
  }
}

void benchScene(const Options& o, const BenchScene& b) {
  const fs::path dir = fs::path(o.out) / b.name;
  fs::create_directories(dir);
  if (o.denoiseOnly) return denoiseOnly(o, b, dir);
  const fs::path sceneJson = dir / "scene.json";
  std::ofstream(sceneJson) << exportScene(b).dump();
  std::printf("\n== %s: %s; 640x480, references %d spp on the %dx%d window at (%d, %d)\n", b.name.c_str(), b.description.c_str(), o.refSpp,
              b.window[2], b.window[3], b.window[0], b.window[1]);
  // Geometry: Cycles' object index at the pixel centres against binsynth's visible ids.
  GroundTruth gt;
  renderBinsynth(b, 1, 0, false, false, &gt);
  const Run index = renderCycles(o, sceneJson, dir / "cycles_index.exr", 1, 0, "--index");
  double partIou = 0;
  ImageU8 mismatch;
  const double agree = idAgreement(gt, index.image, partIou, mismatch);
  writePng(dir / "id_mismatch.png", mismatch);
  std::printf("geometry: same instance id on %.4f%% of pixels (%.0f differ: id_mismatch.png), mean part IoU %.5f (target >= 0.999)%s\n",
              100 * agree, (1 - agree) * gt.width * gt.height, partIou, partIou >= 0.999 ? "" : "  ** BELOW TARGET **");
  const Run refB = renderBinsynth(b, o.refSpp, 12345, true, false);
  const Run refC = renderCycles(o, sceneJson, dir / "cycles_ref.exr", o.refSpp, 12345, "--window");
  writeExr(dir / "binsynth_ref.exr", refB.image);  // beside Cycles' EXRs, for error maps
  if (refC.image.width != b.window[2] || refC.image.height != b.window[3])
    throw std::runtime_error("Cycles' border render is " + std::to_string(refC.image.width) + "x" + std::to_string(refC.image.height) + ", not the window");
  std::printf("references: binsynth %.1f s, Cycles %.1f s; mean linear value binsynth/Cycles %.3f (same scene, ~1 expected)\n", refB.seconds,
              refC.seconds, meanLinear(refB.image) / meanLinear(refC.image));
  std::vector<Run> runsB, runsC, runsD;
  std::vector<double> psnrB, psnrC, psnrD;
  std::printf("%6s %12s %12s %12s %12s\n", "spp", "binsynth_s", "cycles_s", "binsynth_dB", "cycles_dB");
  for (int spp : kSweep) {
    runsB.push_back(renderBinsynth(b, spp, 1, false, false));
    writeExr(dir / ("binsynth_" + std::to_string(spp) + ".exr"), runsB.back().image);
    runsC.push_back(renderCycles(o, sceneJson, dir / ("cycles_" + std::to_string(spp) + ".exr"), spp, 1, ""));
    psnrB.push_back(windowPsnr(runsB.back().image, refB.image, b.window));
    psnrC.push_back(windowPsnr(runsC.back().image, refC.image, b.window));
    std::printf("%6d %12.2f %12.2f %12.2f %12.2f\n", spp, runsB.back().seconds, runsC.back().seconds, psnrB.back(), psnrC.back());
  }
  if (o.denoise) {
    std::printf("denoised binsynth (edge samples x%d):\n%6s %12s %12s %12s %12s\n", b.settings.denoise.edgeSamples, "spp", "mean_spp", "seconds",
                "dB", "denoiser_s");
    for (int spp : kDenoisedSweep) {
      runsD.push_back(renderBinsynth(b, spp, 1, false, true));
      writeExr(dir / ("denoised_" + std::to_string(spp) + ".exr"), runsD.back().image);
      psnrD.push_back(windowPsnr(runsD.back().image, refB.image, b.window));
      std::printf("%6d %12.1f %12.2f %12.2f %12.2f\n", spp, runsD.back().meanSpp, runsD.back().seconds, psnrD.back(), runsD.back().denoiseSeconds);
      if (spp == 16) {
        writeSideBySide(dir / "raw_vs_denoised_16spp.png", runsB.front().image, runsD.back().image);
        writeSideBySide(dir / "denoised_16spp_vs_reference_window.png", crop(runsD.back().image, b.window), refB.image);
      }
    }
  }
  for (const auto& [name, full, ref] : {std::tuple{"binsynth", &runsB.back().image, &refB.image}, std::tuple{"Cycles", &runsC.back().image, &refC.image}}) {
    const auto [dx, dy] = bestWindowOffset(*full, *ref, b.window);
    if (dx != 0 || dy != 0) std::printf("** %s: the reference window matches the full frame best at offset (%d, %d), not (0, 0)\n", name, dx, dy);
  }
  const auto [aB, sB] = fitTime(runsB);
  const auto [aC, sC] = fitTime(runsC);
  std::printf("seconds per spp (640x480, slope over the sweep): binsynth %.4f, Cycles %.4f (%.2fx); fixed cost %.2f s vs %.2f s\n", sB, sC, sC / sB,
              aB, aC);
  const double target50 = psnrC[1] + (psnrC[2] - psnrC[1]) * std::log2(50.0 / 32);
  const double sppB = sppForPsnr(kSweep, psnrB, target50), sppC = 50;
  const double tB = aB + sB * sppB, tC = aC + sC * sppC;
  std::printf("equal noise (Cycles' PSNR at 50 spp, %.2f dB): binsynth needs %.0f spp; time %.2f s vs Cycles %.2f s: binsynth %.2fx as fast\n",
              target50, sppB, tB, tC, tC / tB);
  if (o.denoise) {
    const auto [aD, sD] = fitTime(runsD);
    const double sppD = sppForPsnr(kDenoisedSweep, psnrD, target50);
    if (psnrD[0] >= target50)  // below the sweep: no extrapolation, a bound from its first run
      std::printf("denoised binsynth: already %.2f dB above at %d spp (%.2f s): at least %.2fx Cycles' time\n", psnrD[0] - target50,
                  kDenoisedSweep[0], runsD[0].seconds, tC / runsD[0].seconds);
    else
      std::printf("denoised binsynth at that PSNR: %.1f spp, %.2f s: %.2fx Cycles' time\n", sppD, aD + sD * sppD, tC / (aD + sD * sppD));
  }
  writeSideBySide(dir / "side_by_side_64spp.png", runsB[2].image, runsC[2].image);
  std::printf("side by side (binsynth | Cycles, 64 spp): %s\n", (dir / "side_by_side_64spp.png").c_str());
}

}  // namespace

int main(int argc, char** argv) {
  binsynth::keepFreedHeapForReuse();  // the renderer's memory as `binsynth` runs it
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s PART.ply OUT_DIR [--blender PATH] [--script cycles_render.py] [--ref-spp N] [--scenes a,b] [--denoise | --denoise-only [--spp a,b] | --tune [--spp a,b]] [--edge-samples N] [--reuse-ref] [--seed N]\n", argv[0]);
    return 2;
  }
  Options o;
  o.part = argv[1], o.out = argv[2];
  o.script = (fs::path(argv[0]).parent_path() / "cycles_render.py").string();
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--blender" && i + 1 < argc) o.blender = argv[++i];
    else if (a == "--script" && i + 1 < argc) o.script = argv[++i];
    else if (a == "--ref-spp" && i + 1 < argc) o.refSpp = std::atoi(argv[++i]);
    else if (a == "--denoise") o.denoise = true;
    else if (a == "--denoise-only") o.denoise = o.denoiseOnly = true;
    else if (a == "--tune") o.denoise = o.denoiseOnly = o.tune = true;
    else if (a == "--reuse-ref") o.reuseRef = true;
    else if (a == "--seed" && i + 1 < argc) o.seed = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--edge-samples" && i + 1 < argc) o.edgeSamples = std::max(1, std::atoi(argv[++i]));
    else if (a == "--spp" && i + 1 < argc) {
      o.onlySweep.clear();
      std::stringstream ss(argv[++i]);
      for (std::string s; std::getline(ss, s, ',');) o.onlySweep.push_back(std::max(1, std::atoi(s.c_str())));
      if (!o.onlySweep.empty()) o.tuneSpp = o.onlySweep;
    } else if (a == "--scenes" && i + 1 < argc) {
      o.scenes.clear();
      std::stringstream ss(argv[++i]);
      for (std::string s; std::getline(ss, s, ',');) o.scenes.push_back(s);
    }
  }
  spdlog::set_level(spdlog::level::warn);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // lines as they come, also into a file
  fs::create_directories(o.out);
  PartConfig part;
  part.model = std::make_shared<const Model>(loadModel(o.part, {}));
  BinSpec bin;
  bin.innerSize = Vec3d(200, 150, 80);
  const std::vector<Rigid3d> poses = dropPile(part, bin);
  std::printf("pile: %zu parts of %s (%zu triangles) dropped by binsynth in a 200x150x80 bin; 2 threads each renderer\n", poses.size(),
              o.part.c_str(), part.model->triangleCount());
  if (!o.denoiseOnly) radiometryCheck(o, part, bin, poses);
  for (const std::string& name : o.scenes) {
    BenchScene b = makeBenchScene(name, part, bin, poses, o.out);
    b.settings.denoise.edgeSamples = o.edgeSamples;
    benchScene(o, b);
  }
  return 0;
}
