#include "jobs/naive_job.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>

#include "codebook/rotation_grid.h"
#include "config/render_config.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/hash.h"
#include "core/progress.h"
#include "core/rng.h"
#include "dataset/bop_dataset_writer.h"
#include "dataset/bop_model_writer.h"
#include "dataset/bop_scene_writer.h"
#include "image/image_io.h"
#include "jobs/backgrounds.h"
#include "jobs/generate_job.h"
#include "render/embree_scene.h"
#include "render/ground_truth.h"
#include "render/light_set.h"
#include "render/object_trace.h"
#include "render/render_rgb.h"
#include "render/texture.h"

namespace binsynth {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double triangular(Rng& rng, double a, double c, double b) {  // min a, mode c, max b
  const double u = rng.uniform();
  if (b <= a) return a;
  const double f = (c - a) / (b - a);
  return u < f ? a + std::sqrt(u * (b - a) * (c - a)) : b - std::sqrt((1 - u) * (b - a) * (b - c));
}

// The random crop as a camera change: cutting fractions (l, r, t, b) off the image's sides and
// resizing the rest back to W x H scales K about the cut's corner.
PinholeIntrinsics croppedIntrinsics(Rng& rng, const NaiveConfig& c) {
  PinholeIntrinsics k = c.k;
  const double l = rng.uniform(0, c.cropMax), r = rng.uniform(0, c.cropMax), t = rng.uniform(0, c.cropMax), b = rng.uniform(0, c.cropMax);
  const double sx = 1.0 / (1 - l - r), sy = 1.0 / (1 - t - b);
  k.fx *= sx, k.cx = (k.cx - l * k.width) * sx;
  k.fy *= sy, k.cy = (k.cy - t * k.height) * sy;
  return k;
}

}  // namespace

namespace {

// The instances' translations, as the reference's scenerenderer.py draws them: tz triangular
// about the radius, tx, ty uniform within +-position_fraction of the (uncropped) view, redrawn
// until no two instances lie in nearly the same direction (cosine > kNaiveMaxDirectionCos). The
// reference redraws without end, which hangs when the directions drawn so far leave no room
// (random sequential packing jams); here a placement that needs more than 2 x 10^5 draws for one
// instance starts again from the first instance. The parser refuses configs that cannot fit
// (naiveDirectionsFit), so the restart bound is a guard.
std::vector<Vec3d> drawTranslations(Rng& rng, const NaiveConfig& c, int n, uint64_t index) {
  for (int restart = 0; restart < 200; ++restart) {
    std::vector<Vec3d> t, dirs;
    for (int i = 0; i < n; ++i) {
      for (int attempt = 0; attempt < 200'000; ++attempt) {
        const double tz = triangular(rng, c.distanceMin, c.distanceMode, c.distanceMax);
        const Vec3d p(rng.uniform(-1, 1) * c.positionFraction * tz * c.k.width / c.k.fx,
                      rng.uniform(-1, 1) * c.positionFraction * tz * c.k.height / c.k.fy, tz);
        const Vec3d d = p.normalized();
        bool close = false;
        for (const Vec3d& e : dirs) close = close || e.dot(d) > kNaiveMaxDirectionCos;
        if (close) continue;
        t.push_back(p), dirs.push_back(d);
        break;
      }
      if (static_cast<int>(t.size()) != i + 1) break;  // jammed: start again
    }
    if (static_cast<int>(t.size()) == n) return t;
  }
  throw std::runtime_error(fmt::format("naive image {}: {} instances found no directions {:.1f} degrees apart in 200 tries (raise position_fraction)",
                                       index, n, std::acos(kNaiveMaxDirectionCos) * 180 / 3.14159265358979323846));
}

}  // namespace

Scene drawNaiveScene(const NaiveConfig& c, uint64_t index) {
  Rng rng(deriveSeed(c.seed, index, "naive-scene"));
  Scene s;
  s.camera.intrinsics = rng.uniform() < c.cropProbability ? croppedIntrinsics(rng, c) : c.k;
  s.camera.worldFromCam = Rigid3d::Identity();  // the world is the camera frame
  for (const NaiveObject& o : c.objects) s.models.push_back(o.model);
  const int n = static_cast<int>(rng.uniformInt(c.minInstances, c.maxInstances));
  const std::vector<Vec3d> translations = drawTranslations(rng, c, n, index);
  for (int i = 0; i < n; ++i) {
    const int obj = static_cast<int>(rng.uniformInt(0, static_cast<int64_t>(c.objects.size()) - 1));
    Rigid3d pose = Rigid3d::Identity();
    pose.linear() = haarRandomRotation(rng);
    pose.translation() = translations[i];
    const NaiveObject& o = c.objects[obj];
    Material m = o.material;
    Vec3d colour = o.color, jitter = Vec3d::Ones();
    for (int ch = 0; ch < 3; ++ch) colour[ch] *= (jitter[ch] = rng.uniform(1 - c.colorJitter, 1 + c.colorJitter));
    m.baseColor = colour.cast<float>();
    Instance& inst = s.addInstance(fmt::format("{}_{}", o.name, i), obj, pose, s.addMaterial(m), o.objId);
    if (o.ownLook()) {
      // The file's look per part, its base colour scaled by the jitter (vertex colours: a factor).
      inst.partMaterials.clear();
      for (Material pm : partMaterials(*o.model, o.material, o.appearance)) {
        pm.baseColor = pm.baseColor.cwiseProduct(jitter.cast<float>());
        inst.partMaterials.push_back(s.addMaterial(pm));
      }
    }
  }
  return s;
}

namespace {

// Phong colours from the models' own look (file_colors: use): per pixel, the hit triangle's
// interpolated vertex colour (as the file stores it, as the AAE reference shades) or its
// base-colour texture (sRGB-encoded again), times the part material's base colour factor (the
// jitter). Empty when no instance has a look of its own: then each instance's one colour.
class PhongFileLook {
 public:
  PhongFileLook() = default;
  PhongFileLook(const NaiveConfig& c, const EmbreeScene& es) : scene_(&es.scene()) {
    const Scene& scene = es.scene();
    bool any = false;
    for (const Instance& in : scene.instances) any = any || c.objects[in.modelIndex].ownLook();
    if (!any) return;
    own_.resize(scene.instances.size());
    std::vector<PlacedObject> objects;
    for (size_t i = 0; i < scene.instances.size(); ++i) {
      own_[i] = c.objects[scene.instances[i].modelIndex].ownLook();
      objects.push_back({scene.instances[i].modelIndex, scene.instances[i].worldFromModel});  // the world is the camera frame
    }
    textures_ = std::make_unique<TextureCache>(scene);
    hits_ = traceObjects(es, objects, scene.camera.intrinsics);  // the ground truth's BVH: each model's own
  }
  bool empty() const { return own_.empty(); }
  Vec3d colour(int x, int y, int inst) const {
    const Instance& in = scene_->instances[inst];
    const int m = in.partMaterials[0];
    size_t i = 0;
    if (!own_[inst] || !hits_.at(x, y, i) || hits_.object[i] != inst)
      return scene_->materials[m].baseColor.cast<double>();
    const int part = static_cast<int>(hits_.part[i]);
    const Material& mat = scene_->materials[in.partMaterials[part]];
    const TriangleMesh& mesh = scene_->models[in.modelIndex]->parts[part].mesh;
    const auto& tri = mesh.triangles[hits_.prim[i]];
    const double b[3] = {1.0 - hits_.bary[i].x() - hits_.bary[i].y(), hits_.bary[i].x(), hits_.bary[i].y()};
    Vec3d base = Vec3d::Ones();
    if (!mesh.colors.empty()) {
      base = Vec3d::Zero();
      for (int k = 0; k < 3; ++k) base += b[k] * mesh.colors[tri[k]].cast<double>();
    } else if (const MaterialMaps& maps = textures_->maps(in.partMaterials[part]); maps.hasColor && !mesh.uvs.empty()) {
      Vec2d uv = Vec2d::Zero();
      for (int k = 0; k < 3; ++k) uv += b[k] * mesh.uvs[tri[k]].cast<double>();
      const Vec3d lin = maps.sample(uv).color;
      for (int k = 0; k < 3; ++k) base[k] = linearToSrgb8(static_cast<float>(lin[k])) / 255.0;
    }
    return base.cwiseProduct(mat.baseColor.cast<double>());
  }

 private:
  const Scene* scene_ = nullptr;
  std::vector<char> own_;
  std::unique_ptr<TextureCache> textures_;
  PixelHits hits_;
};

// The image: the instances shaded (Phong with a random light, or path-traced), the background
// where no instance is, then the photometric augmentations.
ImageU8 naiveImage(const NaiveConfig& c, uint64_t index, const EmbreeScene& sceneBvh, const GroundTruth& gt, const BackgroundSource& backgrounds) {
  const Scene& scene = sceneBvh.scene();
  Rng rng(deriveSeed(c.seed, index, "naive-image"));
  const PinholeIntrinsics& k = scene.camera.intrinsics;
  PhongLight light = c.light;
  for (int a = 0; a < 3; ++a) light.positionCam[a] = rng.uniform(c.lightMin[a], c.lightMax[a]);
  light.ambient += c.lightJitter * rng.uniform(-1, 1);
  light.diffuse += c.lightJitter * rng.uniform(-1, 1);
  light.specular += c.lightJitter * rng.uniform(-1, 1);
  ImageU8 img = backgrounds.draw(rng, k.width, k.height);
  const PhongFileLook fileLook = c.pathTraced ? PhongFileLook() : PhongFileLook(c, sceneBvh);
  ImageF path;
  if (c.pathTraced) {
    Scene lit = scene;
    Light point;
    point.type = LightType::Point;
    point.position = light.positionCam;
    // As in the AAE crops: a white Lambertian surface facing the light at the instances'
    // centroid gets radiance `diffuse`; a constant environment of radiance `ambient`.
    Vec3d centroid = Vec3d::Zero();
    for (const Instance& in : scene.instances) centroid += in.worldFromModel.translation() / double(scene.instances.size());
    const double dm = (light.positionCam - centroid).norm() * 1e-3;
    point.intensity = light.diffuse * 3.14159265358979323846 * dm * dm;
    Light env;
    env.type = LightType::Environment;
    env.intensity = light.ambient;
    lit.lights = {point, env};
    EmbreeDevice device;
    const EmbreeScene es(device, lit, BvhPrecision::Fast);
    PathTracerSettings st = c.pathTracer;
    st.seed = deriveSeed(c.seed, index, "naive-path");
    path = renderRgb(es, LightSet(lit.lights), TextureCache(lit), st, gt);
  }
  for (int y = 0; y < k.height; ++y)
    for (int x = 0; x < k.width; ++x) {
      const size_t i = gt.index(x, y);
      const int inst = gt.instance[i];
      if (inst < 0) continue;
      if (c.pathTraced) {
        for (int ch = 0; ch < 3; ++ch) img.at(x, y, ch) = linearToSrgb8(path.at(x, y, ch));
        continue;
      }
      const Vec3d colour = fileLook.empty() ? scene.materials[scene.instances[inst].partMaterials[0]].baseColor.cast<double>() : fileLook.colour(x, y, inst);
      const Vec3d v = phongShade(light, colour, k.camRayThrough(x, y) * double(gt.depth[i]), gt.normal[i].cast<double>());
      for (int ch = 0; ch < 3; ++ch) img.at(x, y, ch) = static_cast<uint8_t>(std::lround(255.0 * std::clamp(v[ch], 0.0, 1.0)));
    }
  AugmentationPipeline(c.augment).apply(img, rng);
  return img;
}

DatasetJobContent naiveContent(const NaiveConfig& c, int chunks) {
  DatasetJobContent d;
  const PinholeIntrinsics& K = c.k;
  const std::string cameraJson = json{{"cx", K.cx}, {"cy", K.cy}, {"depth_scale", c.depthScale}, {"fx", K.fx}, {"fy", K.fy}, {"height", K.height}, {"width", K.width}}.dump(2) + "\n";
  json meshes = json::object();
  for (const NaiveObject& o : c.objects) {
    // The model as written keeps its own colours and texture when the set renders them.
    const BopPly ply = bopPly(*o.model, o.appearance, o.objId);
    d.models.push_back({o.objId, ply.text, modelInfo(*o.model), ply.textureName, ply.textureSource.empty() ? "" : readFileBytes(ply.textureSource)});
    meshes[o.model->source] = fmt::format("{:016x}", modelContentHash(*o.model));
  }
  d.datasetFields = {{"name", c.name}, {"split", "train_naive"}, {"visible_mask_mode", visibleMaskModeName(c.visibility.mode)},
                     {"visible_mask_rule", visibleMaskRuleText(c.visibility)}, {"depth_scale", c.depthScale}};
  json config = c.configJson;
  config["seed"] = std::to_string(c.seed);
  d.job = {{"generator", std::string("binsynth naive ") + BINSYNTH_VERSION}, {"first_scene", 0}, {"scenes", chunks}, {"views", c.imagesPerChunk},
           {"seed", c.seed}, {"config", config}, {"meshes", meshes}};
  if (c.pathTraced) d.job["render"] = renderRecord(c.pathTracer);
  d.cameraFiles = {{"camera.json", cameraJson}};
  d.job["config_hash"] = fmt::format("{:016x}", fnv1a64(d.job.dump() + cameraJson + d.datasetFields.dump()));
  return d;
}

BopWriteOptions naiveWriteOptions(const NaiveConfig& c) {
  BopWriteOptions wo;
  wo.rgbFormat = c.rgbFormat;
  wo.jpegQuality = c.jpegQuality;
  wo.depthScale = c.depthScale;
  wo.visibility = c.visibility;
  wo.datasetName = c.name;
  for (const NaiveObject& o : c.objects) wo.categories.push_back({o.objId, o.name});
  return wo;
}

struct NaiveView {
  Scene scene;
  GroundTruth gt;
  ImageU8 image;
};

// Views are rendered in parallel batches and written in order (the bytes do not depend on the
// threads).
void makeChunk(const NaiveConfig& c, int chunk, const fs::path& dir, const BackgroundSource& bg, NaiveStats& st, Progress& progress) {
  BopSceneWriter writer(dir, chunk, naiveWriteOptions(c));
  GroundTruthOptions gto;
  gto.amodalDepth = c.visibility.mode == VisibleMaskMode::Bop19;
  EmbreeDevice device;
  int instances = 0;
  const int batch = 8;
  for (int b0 = 0; b0 < c.imagesPerChunk; b0 += batch) {
    std::vector<NaiveView> views(static_cast<size_t>(std::min(batch, c.imagesPerChunk - b0)));
    tbb::parallel_for(size_t(0), views.size(), [&](size_t i) {
      setTracingFloatMode();
      const uint64_t index = static_cast<uint64_t>(chunk) * c.imagesPerChunk + b0 + i;
      NaiveView& v = views[i];
      v.scene = drawNaiveScene(c, index);
      const EmbreeScene es(device, v.scene);
      v.gt = renderGroundTruth(es, gto);
      v.image = naiveImage(c, index, es, v.gt, bg);
    });
    for (size_t i = 0; i < views.size(); ++i) {
      writer.addView(b0 + static_cast<int>(i), views[i].scene, views[i].gt, views[i].image);
      instances += static_cast<int>(views[i].scene.instances.size());
      ++st.images;
      progress.imageDone();
    }
  }
  writer.addSceneFile("scene_naive.json", {{"generator", "binsynth naive"}, {"instances", instances},
                                           {"note", "one image per view, each with its own instances and cam_K (random crops change K)"}});
  writer.finish();
  st.instances += instances;
  ++st.chunks;
  progress.sceneDone(chunk, instances);
}

}  // namespace

NaiveStats runNaive(const NaiveConfig& c, const fs::path& outDir, const NaiveOptions& opts) {
  const auto t0 = std::chrono::steady_clock::now();
  NaiveStats st;
  const BackgroundSource backgrounds(c.backgroundFolder, c.backgroundMinScale);
  const int chunks = c.images / c.imagesPerChunk;
  const BopDatasetWriter out(outDir, naiveContent(c, chunks), opts.overwrite);  // after every input check
  std::vector<int> todo;
  for (int k = 0; k < chunks; ++k)
    if (sceneInShard(k, opts.shardIndex, opts.shardCount)) {
      if (BopSceneWriter::complete(out.sceneDir(k))) ++st.skipped;
      else todo.push_back(k);
    }
  if (st.skipped) spdlog::info("naive: {} chunks already complete in {}: skipped", st.skipped, outDir.string());
  Progress progress(static_cast<int>(todo.size()), c.imagesPerChunk, opts.progressBar);
  for (const int k : todo) {
    const fs::path dir = out.sceneDir(k);
    std::optional<FileLock> lock = out.claimScene(k);
    if (!lock || BopSceneWriter::complete(dir)) {
      ++(lock ? st.skipped : st.claimedElsewhere);
      progress.sceneSkipped();
      continue;
    }
    for (const char* sub : {"", "rgb", "depth", "mask", "mask_visib"}) removeStalePartials(dir / sub, true);
    try {
      makeChunk(c, k, dir, backgrounds, st, progress);
    } catch (...) {
      std::error_code ignored;
      fs::remove_all(dir, ignored);  // a failed chunk leaves nothing that looks complete
      throw;
    }
  }
  const FinalizeResult fin = out.finalize();
  st.cocoWritten = fin.written;
  st.incomplete = fin.incomplete;
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

}  // namespace binsynth
