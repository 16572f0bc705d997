#include "dataset/bop_validator.h"

#include "core/json_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "assets/model_loader.h"
#include "core/error.h"
#include "core/graph_layers.h"
#include "dataset/bop_dataset_writer.h"
#include "dataset/bop_layout.h"
#include "dataset/bop_symmetry.h"
#include "dataset/camera_json.h"
#include "dataset/dataset_coco.h"
#include "dataset/pile_check.h"
#include "image/image_io.h"
#include "render/embree_scene.h"
#include "render/ground_truth.h"

namespace binsynth {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Checker {
  ValidationReport& r;
  size_t max;
  bool add(const std::string& p) {
    if (r.problems.size() < max) r.problems.push_back(p);
    return false;
  }
};

bool loadJson(const fs::path& f, json& j, Checker& c) {
  std::ifstream in(f);
  if (!in) return c.add(f.string() + ": missing");
  try {
    in >> j;
  } catch (const std::exception& e) {
    return c.add(f.string() + ": not valid JSON: " + e.what());
  }
  return true;
}

bool numbers(const json& v, size_t n) {
  if (!v.is_array() || v.size() != n) return false;
  for (const auto& x : v)
    if (!x.is_number()) return false;
  return true;
}

}  // namespace

// A BOP root holds models/ or at least one split folder whose scene folders hold scene_gt.json.
static bool looksLikeBopRoot(const fs::path& root) {
  std::error_code ec;
  if (fs::is_directory(root / "models", ec)) return true;
  for (const auto& split : fs::directory_iterator(root, ec))
    if (split.is_directory(ec))
      for (const auto& scene : fs::directory_iterator(split.path(), ec))
        if (!sceneLayouts(scene.path()).empty()) return true;
  return false;
}

static std::string notABopRoot(const fs::path& root) {
  std::string hint;
  std::error_code ec;
  for (const auto& child : fs::directory_iterator(root, ec))
    if (child.is_directory(ec) && looksLikeBopRoot(child.path())) {
      hint = "; " + child.path().string() + " is one";
      break;
    }
  if (hint.empty() && root.filename() == "models") hint = "; give the folder that holds models/";
  return root.string() + ": not a BOP dataset root (one holds models/obj_XXXXXX.ply with models_info.json, and split folders such as " +
         "train_pbr/ with scene folders 000000/ holding scene_gt.json, scene_camera.json, rgb/, depth/, mask/, mask_visib/)" + hint;
}

static void checkDatasetCoco(const fs::path& root, const json& m, const std::vector<int>& ids, const std::vector<int>& missing, const BopLayout& L,
                             Checker& c);

// binsynth's own datasets say how many scenes and views they hold: every scene must be there and
// complete (its scene_gt_coco.json is written last) with every view, else the dataset is an
// unfinished run or one shard's share.
static void checkSceneCount(const fs::path& root, Checker& c) {
  const fs::path meta = root / "binsynth_dataset.json";
  if (!fs::exists(meta)) return;
  json m;
  if (!loadJson(meta, m, c)) return;
  const std::vector<std::pair<int, int>> scenes = datasetScenesAndViews(m);
  const fs::path split = root / m.value("split", std::string("train_pbr"));
  std::vector<int> ids;
  for (const auto& [k, views] : scenes) ids.push_back(k);
  const std::vector<BopLayout> layouts = datasetLayouts(m);
  const std::vector<int> missing = incompleteScenes(split, ids, layouts);
  if (!missing.empty())
    c.add(fmt::format("{}: {} of {} scenes are missing or incomplete ({}): an unfinished run or one shard's share; run the same generate "
                      "command (every shard) again to complete it",
                      split.string(), missing.size(), ids.size(), sceneList(missing)));
  for (const auto& [k, views] : scenes)
    for (const BopLayout& L : layouts) {
      const fs::path sc = split / fmt::format("{:06d}", k) / L.sceneFile("scene_camera");
      json cam;
      if (!readJsonFile(sc, cam)) continue;  // missing or damaged: reported by the scene checks
      if (static_cast<int>(cam.size()) != views) c.add(fmt::format("{}: {} views, binsynth_dataset.json says {}", sc.string(), cam.size(), views));
    }
  for (const BopLayout& L : layouts) checkDatasetCoco(root, m, ids, missing, L, c);
}

// The dataset COCO (one per sensor of a rig) is the scenes' scene_gt_coco merged: anything else is damage.
static void checkDatasetCoco(const fs::path& root, const json& m, const std::vector<int>& ids, const std::vector<int>& missing, const BopLayout& L,
                             Checker& c) {
  const fs::path coco = root / L.datasetCoco();
  if (!ids.empty() && missing.empty() && !fs::is_regular_file(coco))
    c.add(coco.string() + ": missing although every scene is complete; run binsynth finalize " + root.string());
  if (ids.empty() || !missing.empty() || !fs::is_regular_file(coco)) return;
  // The dataset COCO is the scenes' scene_gt_coco.json merged: anything else is damage.
  std::string want;
  try {
    want = datasetCocoText(root, m.value("split", std::string("train_pbr")), ids, m.value("name", std::string("binsynth")), L);
  } catch (const std::exception& e) {
    c.add(coco.string() + ": cannot be checked: " + e.what());
    return;
  }
  std::ifstream in(coco, std::ios::binary);
  json j;
  try {
    j = json::parse(in);
  } catch (const std::exception& e) {
    c.add(coco.string() + ": not valid JSON (truncated?): " + e.what());
    return;
  }
  const json w = json::parse(want);
  if (j == w) return;  // the same content, however it is formatted
  c.add(fmt::format("{}: differs from the scenes' scene_gt_coco.json merged ({} images and {} annotations, the scenes hold {} and {}); run binsynth "
                    "finalize {} to write it again",
                    coco.string(), j.value("images", json::array()).size(), j.value("annotations", json::array()).size(), w["images"].size(),
                    w["annotations"].size(), root.string()));
}

// The files a dataset's root must hold: camera*.json for any BOP dataset; binsynth's record,
// camera.json and models_info.json for one binsynth wrote (its scenes hold scene_physics.json
// or scene_naive.json).
static void checkRootFiles(const fs::path& root, const std::vector<fs::path>& splits, Checker& c) {
  std::error_code ec;
  bool camera = false;
  for (const auto& e : fs::directory_iterator(root, ec)) {
    const std::string n = e.path().filename().string();
    camera = camera || (n.rfind("camera", 0) == 0 && e.path().extension() == ".json" && e.is_regular_file(ec));
  }
  if (!camera) c.add(root.string() + ": no camera.json (or camera_*.json) at the root");
  bool ours = fs::exists(root / "binsynth_dataset.json", ec);
  for (const fs::path& split : splits)
    for (const auto& sd : fs::directory_iterator(split, ec))
      ours = ours || fs::exists(sd.path() / "scene_physics.json", ec) || fs::exists(sd.path() / "scene_naive.json", ec);
  if (!ours) return;
  json record;
  readJsonFile(root / "binsynth_dataset.json", record);
  std::vector<std::string> files = {"binsynth_dataset.json", "models/models_info.json"};
  for (const BopLayout& L : datasetLayouts(record)) files.push_back(L.rootCamera());
  for (const std::string& f : files)
    if (!fs::is_regular_file(root / f, ec))
      c.add((root / f).string() + ": missing (its scenes were written by binsynth, whose datasets always hold it)");
}

// The model alone at camFromModel, traced with intrinsics K (its own small scene).
static void renderAlone(const EmbreeDevice& device, const std::shared_ptr<const Model>& m, const Rigid3d& camFromModel,
                        const PinholeIntrinsics& K, GroundTruth& out) {
  Scene scene;
  scene.camera.intrinsics = K;
  scene.models.push_back(m);
  scene.addMaterial(Material{});
  scene.addInstance("object", 0, camFromModel, 0);
  EmbreeScene es(device, scene);
  tracePrimary(es, out);
}

// bbox_obj the way the BOP toolkit makes it: the box of the pixels the posed model covers on a
// canvas three times the image's size (x in [-W, 2W), y in [-H, 2H)), traced only inside the
// rectangle of its projected vertices. Inclusive pixel bounds {xmin, ymin, xmax, ymax}; false
// when the model reaches behind the camera or covers no pixel.
static bool amodalBox(const EmbreeDevice& device, const std::shared_ptr<const Model>& m, const Rigid3d& camFromModel,
                      const PinholeIntrinsics& K, int box[4]) {
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (const auto& part : m->parts)
    for (const auto& v : part.mesh.positions) {
      const Vec3d pc = camFromModel * v.cast<double>();
      if (pc.z() <= 0) return false;
      Vec2d uv;
      if (!K.projectInDomain(pc, uv)) {  // beyond a lens distortion's one-to-one region: the whole canvas
        lo[0] = lo[1] = -1e300, hi[0] = hi[1] = 1e300;
        continue;
      }
      for (int a = 0; a < 2; ++a) lo[a] = std::min(lo[a], uv[a]), hi[a] = std::max(hi[a], uv[a]);
    }
  const int x0 = std::max(-K.width, static_cast<int>(std::floor(std::max(lo[0], -1e7))) - 2);
  const int y0 = std::max(-K.height, static_cast<int>(std::floor(std::max(lo[1], -1e7))) - 2);
  const int x1 = std::min(2 * K.width - 1, static_cast<int>(std::ceil(std::min(hi[0], 1e7))) + 2);
  const int y1 = std::min(2 * K.height - 1, static_cast<int>(std::ceil(std::min(hi[1], 1e7))) + 2);
  if (x1 < x0 || y1 < y0) return false;
  PinholeIntrinsics crop = K;
  crop.cx = K.cx - x0;
  crop.cy = K.cy - y0;
  crop.width = x1 - x0 + 1;
  crop.height = y1 - y0 + 1;
  GroundTruth g;
  renderAlone(device, m, camFromModel, crop, g);
  box[0] = box[1] = std::numeric_limits<int>::max();
  box[2] = box[3] = std::numeric_limits<int>::min();
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      if (g.depth[g.index(x, y)] > 0) {
        box[0] = std::min(box[0], x0 + x), box[1] = std::min(box[1], y0 + y);
        box[2] = std::max(box[2], x0 + x), box[3] = std::max(box[3], y0 + y);
      }
  return box[0] <= box[2];
}
// The posed model rendered alone with the same K, against mask, depth and bbox_obj: an
// independent render, not the writer's amodal pass.
static void checkInstanceGeometry(const EmbreeDevice& device, const std::shared_ptr<const Model>& m, const Mat3d& R, const Vec3d& t,
                                  const PinholeIntrinsics& K, const ImageU8& mask, const ImageU8& visib, const ImageU16& depth,
                                  double depthScale, const json* gtInfo, const std::string& w, Checker& c) {
  Rigid3d camFromModel = Rigid3d::Identity();
  camFromModel.linear() = R;
  camFromModel.translation() = t;
  GroundTruth alone;
  renderAlone(device, m, camFromModel, K, alone);
  int64_t inter = 0, uni = 0, depthBad = 0, depthChecked = 0;
  for (size_t p = 0; p < mask.pixels.size(); ++p) {
    const bool a = alone.depth[p] > 0, b = mask.pixels[p] > 0;
    inter += a && b;
    uni += a || b;
    if (visib.pixels[p] > 0 && depth.pixels[p] > 0 && alone.depth[p] > 0) {
      // At a visible pixel the scene surface is the model's, or (bop19 masks) another surface
      // at most delta in front of it (15 mm, the largest delta BOP uses).
      ++depthChecked;
      const double behind = depth.pixels[p] * depthScale - alone.depth[p];
      if (behind > std::max(1.0, 2 * depthScale) || behind < -15.0 - std::max(1.0, 2 * depthScale)) ++depthBad;
    }
  }
  if (uni > 0 && double(inter) / double(uni) < 0.9)
    c.add(w + fmt::format(": mask and the posed model's silhouette disagree (IoU {:.2f}); wrong pose, units or mask?", double(inter) / double(uni)));
  if (depthChecked > 20 && depthBad > depthChecked / 10)
    c.add(w + fmt::format(": depth at {} of {} visible pixels lies behind the posed model by > {:.1f} mm or in front by > 15 mm (depth_scale or pose wrong?)",
                          depthBad, depthChecked, std::max(1.0, 2 * depthScale)));
  if (!gtInfo) return;
  const json& bb = gtInfo->value("bbox_obj", json());
  if (!numbers(bb, 4) || bb[0].get<int>() == -1) return;
  int box[4];
  if (!amodalBox(device, m, camFromModel, K, box)) return;
  const int want[4] = {bb[0].get<int>(), bb[1].get<int>(), bb[0].get<int>() + bb[2].get<int>(), bb[1].get<int>() + bb[3].get<int>()};
  for (int i = 0; i < 4; ++i)
    if (std::abs(box[i] - want[i]) > 1) {
      c.add(w + fmt::format(": bbox_obj [{}, {}, {}, {}] differs from the posed model's silhouette on the 3x canvas [{}, {}, {}, {}] by more than 1 px",
                            want[0], want[1], want[2] - want[0], want[3] - want[1], box[0], box[1], box[2] - box[0], box[3] - box[1]));
      return;
    }
}

// models_info's symmetries: well formed (proper rotations, about the model), and mapping the
// model onto itself within 1 % of its diameter (tessellated curved surfaces are not exact).
template <typename ModelOf>
static void checkSymmetries(const fs::path& root, const json& modelsInfo, ModelOf&& model, Checker& c) {
  if (!modelsInfo.is_object()) return;
  for (auto it = modelsInfo.begin(); it != modelsInfo.end(); ++it) {
    const json& e = it.value();
    if (!e.is_object() || (!e.contains("symmetries_discrete") && !e.contains("symmetries_continuous"))) continue;
    const std::string where = (root / "models" / "models_info.json").string() + " obj_id " + it.key();
    SymmetrySpec spec;
    try {
      spec = symmetriesFromJson(e, where);
    } catch (const std::exception& ex) {
      c.add(ex.what());
      continue;
    }
    const Vec3d lo(e.value("min_x", 0.0), e.value("min_y", 0.0), e.value("min_z", 0.0));
    const Vec3d hi = lo + Vec3d(e.value("size_x", 0.0), e.value("size_y", 0.0), e.value("size_z", 0.0));
    const std::vector<std::string> problems = symmetryProblems(spec, lo, hi);
    for (const std::string& p : problems) c.add(where + ": " + p);
    const auto m = model(std::atoi(it.key().c_str()));
    if (!problems.empty() || !m) continue;
    const double tol = 0.01 * e.value("diameter", (hi - lo).norm());
    const std::vector<double> misfit = symmetryMisfit(*m, spec);
    for (size_t i = 0; i < misfit.size(); ++i)
      if (misfit[i] > tol)
        c.add(where + fmt::format(": {}[{}] does not map the model onto itself: transformed vertices lie up to {:.3f} mm off its surface (limit {:.3f})",
                                  i < spec.discrete.size() ? "symmetries_discrete" : "symmetries_continuous",
                                  i < spec.discrete.size() ? i : i - spec.discrete.size(), misfit[i], tol));
  }
}

// What a sensor's images are: the modalities and whether its depth is a sensor model's.
struct SensorExpect {
  bool rgb = true, gray = false, depth = true;
  bool sensorDepthOnly = false;  // the depth is a sensor model's (no depth_gt beside it): not compared with the geometry
};

// From binsynth_dataset.json when it says (a rig's "sensors", or "modalities"), else from the
// folders there: rgb and depth as BOP's classic layout, grey where a gray folder is.
static SensorExpect expectedImages(const json& record, const fs::path& sd, const BopLayout& L) {
  SensorExpect e;
  std::error_code ec;
  auto fromList = [&](const json& m) {
    e.rgb = e.gray = e.depth = false;
    for (const json& x : m) {
      const std::string n = x.is_string() ? x.get<std::string>() : "";
      e.rgb |= n == "rgb", e.gray |= n == "gray", e.depth |= n == "depth";
    }
  };
  bool known = false;
  if (record.is_object() && record.contains("sensors") && record["sensors"].is_array())
    for (const json& s : record["sensors"])
      if (s.is_object() && s.value("name", std::string()) == L.sensor) {
        if (s.contains("modalities") && s["modalities"].is_array()) fromList(s["modalities"]), known = true;
        e.sensorDepthOnly = s.value("depth_images", std::string("clean")) == "sensor";
      }
  if (!known && L.sensor.empty() && record.is_object()) {
    if (record.contains("modalities") && record["modalities"].is_array()) fromList(record["modalities"]), known = true;
    e.sensorDepthOnly = record.value("depth_images", std::string("clean")) == "sensor";
  }
  if (!known) {
    e.gray = fs::is_directory(sd / L.folder("gray"), ec);
    e.rgb = !e.gray || fs::is_directory(sd / L.folder("rgb"), ec);
    e.depth = !L.sensor.empty() ? fs::is_directory(sd / L.folder("depth"), ec) : true;
  }
  return e;
}

// The first of the files that exists, else the first.
static fs::path firstExisting(const fs::path& dir, const std::string& stem, const std::vector<std::string>& exts) {
  std::error_code ec;
  for (const std::string& x : exts)
    if (fs::is_regular_file(dir / (stem + x), ec)) return dir / (stem + x);
  return dir / (stem + exts[0]);
}

// One 8-bit image of `channels` channels (grey: 8 or 16-bit, one channel), decoded in full.
static void checkImageFile(const fs::path& f, const char* what, int channels, bool sixteenOk, int w, int h, const std::string& where, Checker& c) {
  try {
    int cw = 0, ch = 0, cc = 0;
    if (sixteenOk) {
      try {
        const ImageU16 g = readImageU16(f);
        cw = g.width, ch = g.height, cc = g.channels;
      } catch (const InputError&) {
        const ImageU8 g = readImageU8(f);
        cw = g.width, ch = g.height, cc = g.channels;
      }
    } else {
      const ImageU8 g = readImageU8(f);
      cw = g.width, ch = g.height, cc = g.channels;
    }
    if (cc != channels) c.add(where + fmt::format(": the {} image {} has {} channels, not {}", what, f.string(), cc, channels));
    if (w > 0 && (cw != w || ch != h)) c.add(where + fmt::format(": the {} image is {} x {}, the depth image and masks {} x {} ({})", what, cw, ch, w, h, f.string()));
  } catch (const std::exception& e) {
    c.add(std::string(e.what()));
  }
}

using SurfaceOf = std::function<std::shared_ptr<const PartSurface>(int)>;

Rigid3d poseOfEntry(const json& e) {
  Rigid3d x = Rigid3d::Identity();
  for (int i = 0; i < 9; ++i) x.linear()(i / 3, i % 3) = e["cam_R_m2c"][i].get<double>();
  for (int i = 0; i < 3; ++i) x.translation()[i] = e["cam_t_m2c"][i].get<double>();
  return x;
}

// The nearest approach of two posed render meshes, up to `limit` (camera frame poses).
double meshGap(const PartSurface& a, const Rigid3d& camFromA, const PartSurface& b, const Rigid3d& camFromB, double limit) {
  const Rigid3d bFromA = camFromB.inverse(Eigen::Isometry) * camFromA;
  double best = limit;
  for (const Vec3d& v : a.vertices) best = std::min(best, b.query.distance(bFromA * v, best));
  const size_t stride = std::max<size_t>(1, a.samples.size() / 4000);
  for (size_t i = 0; i < a.samples.size() && best > 0; i += stride) best = std::min(best, b.query.distance(bFromA * a.samples[i], best));
  return best;
}

// One image's scene_pick entries against its scene_gt, masks and depth: every rests_on pair
// within 1 mm on the posed render meshes, free and layer consistent with the graph, every
// suction point on the instance's visible surface (its pixel in mask_visib, the depth there
// within max(1, 2 depth_scale) mm of its z), grasps with rotations.
void checkPickImage(const fs::path& sd, const BopLayout& L, const std::string& imName, const json& entries, const json& gtList, const PinholeIntrinsics& K,
                    const ImageU16& depth, double depthScale, const SurfaceOf& surfaceOf, const std::string& where, Checker& c) {
  if (!entries.is_array() || entries.size() != gtList.size()) {
    c.add(where + ": " + L.sceneFile("scene_pick") + fmt::format(" has {} entries, scene_gt {}", entries.is_array() ? entries.size() : 0, gtList.size()));
    return;
  }
  const size_t n = entries.size();
  std::vector<std::vector<int>> above(n);
  for (size_t g = 0; g < n; ++g) {
    const json& e = entries[g];
    const std::string w = where + fmt::format(" pick {}", g);
    if (!e.is_object() || !e.value("rests_on", json()).is_array() || !e.value("free", json()).is_boolean() || !e.value("layer", json()).is_number_integer()) {
      c.add(w + ": needs rests_on (a list), free (true/false) and layer (an integer)");
      return;
    }
    for (const json& r : e["rests_on"]) {
      if (r.is_string()) {
        if (r != "bin" && r != "floor" && r != "distractor") c.add(w + ": rests_on names '" + r.get<std::string>() + "' (bin, floor, distractor or a gt index)");
        continue;
      }
      if (!r.is_number_integer() || r.get<int>() < 0 || r.get<size_t>() >= n || r.get<size_t>() == g) {
        c.add(w + ": rests_on holds " + r.dump() + ", not another gt index of the image");
        continue;
      }
      const int j = r.get<int>();
      above[j].push_back(static_cast<int>(g));
      const auto sa = surfaceOf(gtList[g].value("obj_id", 0)), sb = surfaceOf(gtList[j].value("obj_id", 0));
      if (!sa || !sb) continue;
      const double gap = meshGap(*sa, poseOfEntry(gtList[g]), *sb, poseOfEntry(gtList[j]), 1.0);
      if (gap >= 1.0) c.add(w + fmt::format(": rests on gt {} but the posed render meshes are at least 1 mm apart", j));
    }
  }
  std::vector<ImageU8> visib(n);
  const std::vector<int> layers = pileLayers(above);
  for (size_t g = 0; g < n; ++g) {
    const json& e = entries[g];
    const std::string w = where + fmt::format(" pick {}", g);
    const int want = layers[g];
    if (e["free"].get<bool>() != above[g].empty()) c.add(w + fmt::format(": free is {}, but {} parts rest on it", e["free"].get<bool>(), above[g].size()));
    if (e["layer"].get<int>() != want) c.add(w + fmt::format(": layer {}, the parts on it make it {}", e["layer"].get<int>(), want));
    for (const json& s : e.value("suction", json::array())) {
      if (!numbers(s.value("point", json()), 3) || !numbers(s.value("normal", json()), 3) || !s.value("seal", json()).is_number()) {
        c.add(w + ": a suction entry needs point, normal (3 numbers each) and seal");
        break;
      }
      const Vec3d p(s["point"][0], s["point"][1], s["point"][2]), nrm(s["normal"][0], s["normal"][1], s["normal"][2]);
      const double seal = s["seal"];
      if (std::abs(nrm.norm() - 1) > 1e-4 || !(seal > 0 && seal <= 1)) c.add(w + ": a suction normal is not a unit vector, or its seal is not in (0, 1]");
      Vec2d uv;
      if (!(p.z() > 0) || !K.projectInDomain(p, uv)) {
        c.add(w + ": a suction point lies outside the image");
        continue;
      }
      const int x = static_cast<int>(std::lround(uv.x())), y = static_cast<int>(std::lround(uv.y()));
      if (visib[g].width == 0) try {
          visib[g] = readImageU8(sd / L.folder("mask_visib") / fmt::format("{}_{:06d}.png", imName, g));
        } catch (const std::exception& ex) {
          c.add(w + ": " + ex.what());
          break;
        }
      if (x < 0 || y < 0 || x >= visib[g].width || y >= visib[g].height || !visib[g].at(x, y)) {
        c.add(w + fmt::format(": suction point ({:.2f}, {:.2f}, {:.2f}) mm projects to pixel ({}, {}), outside its mask_visib", p.x(), p.y(), p.z(), x, y));
        continue;
      }
      if (depth.width == visib[g].width && depth.at(x, y) > 0) {
        const double d = depth.at(x, y) * depthScale;
        if (std::abs(d - p.z()) > std::max(1.0, 2 * depthScale))
          c.add(w + fmt::format(": suction point at z {:.2f} mm, the depth at its pixel {:.2f} mm: not on the visible surface", p.z(), d));
      }
    }
    for (const json& gr : e.value("grasps", json::array())) {
      if (!numbers(gr.value("center", json()), 3) || !numbers(gr.value("R", json()), 9) || !gr.value("width", json()).is_number()) {
        c.add(w + ": a grasp needs center (3), R (9, row-major) and width");
        break;
      }
      Mat3d R;
      for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = gr["R"][i].get<double>();
      if ((R * R.transpose() - Mat3d::Identity()).cwiseAbs().maxCoeff() > 1e-4 || std::abs(R.determinant() - 1) > 1e-4 || !(gr["width"].get<double>() > 0))
        c.add(w + ": a grasp's R is not a rotation, or its width is not > 0");
    }
  }
}

// A scene's files of one sensor (layout L): cam and gt return its scene_camera and scene_gt.
struct SensorFiles {
  json cam, gt;
  bool ok = false;
};

static SensorFiles checkSensorFiles(const fs::path& sd, const BopLayout& L, bool pbr, const SensorExpect& expect, const json& modelsInfo,
                                    const std::function<std::shared_ptr<const Model>(int)>& model, const SurfaceOf& surfaceOf,
                                    const EmbreeDevice& device, int imageStride, ValidationReport& rep, Checker& c) {
  SensorFiles out;
  const std::string S = sd.string() + L.label();
  json& cam = out.cam;
  json& gt = out.gt;
  json info, pick;
  const bool havePick = fs::exists(sd / L.sceneFile("scene_pick")) && loadJson(sd / L.sceneFile("scene_pick"), pick, c);
  if (!loadJson(sd / L.sceneFile("scene_camera"), cam, c) || !loadJson(sd / L.sceneFile("scene_gt"), gt, c)) return out;
  out.ok = true;
  const bool haveInfo = loadJson(sd / L.sceneFile("scene_gt_info"), info, c);
  for (auto it = cam.begin(); it != cam.end(); ++it) {
    const std::string key = it.key();
    ++rep.images;
    const std::string where = S + " image " + key;
    if (key.empty() || key.find_first_not_of("0123456789") != std::string::npos) c.add(where + ": image id is not a plain integer key");
    const json& cm = it.value();
    if (!numbers(cm.value("cam_K", json()), 9)) {
      c.add(where + ": cam_K must be 9 numbers");
      continue;
    }
    if (!cm.contains("depth_scale") || !cm["depth_scale"].is_number() || !(cm["depth_scale"].get<double>() > 0)) {
      c.add(where + ": depth_scale missing or not > 0");
      continue;
    }
    const double depthScale = cm["depth_scale"];
    const bool full = (rep.images - 1) % imageStride == 0;
    rep.imagesChecked += full;
    const int im = std::atoi(key.c_str());
    const std::string imName = fmt::format("{:06d}", im);
    // BOP's PBR splits use .jpg and the others .png; either is a readable image.
    const fs::path rgb = firstExisting(sd / L.folder("rgb"), imName, pbr ? std::vector<std::string>{".jpg", ".png"} : std::vector<std::string>{".png", ".jpg"});
    const fs::path gray = firstExisting(sd / L.folder("gray"), imName, {".png", ".tif", ".jpg"});
    // A sensor model's depth (binsynth's output.depth: sensor | both) is not the geometry's:
    // the clean depth of depth_gt/ is checked where written, else the depth is not compared.
    ImageU16 depth;
    if (full && expect.depth) try {
        const fs::path clean = firstExisting(sd / L.folder("depth_gt"), imName, {".png", ".tif"});
        const fs::path written = firstExisting(sd / L.folder("depth"), imName, {".png", ".tif"});
        depth = readImageU16(fs::is_regular_file(clean) ? clean : written);
        if (expect.sensorDepthOnly && !fs::is_regular_file(clean)) std::fill(depth.pixels.begin(), depth.pixels.end(), 0);
        const int64_t saturated = std::count(depth.pixels.begin(), depth.pixels.end(), uint16_t(65535));
        if (saturated > 0)
          c.add(where + fmt::format(": {} depth pixels are 65535, the largest 16-bit value: depth saturated (depth_scale {} mm is too small for "
                                    "{:.0f} mm and beyond)",
                                    saturated, depthScale, 65535 * depthScale));
      } catch (const std::exception& e) {
        c.add(std::string(e.what()));
      }
    if (!gt.contains(key)) {
      c.add(where + ": in " + L.sceneFile("scene_camera") + " but not in " + L.sceneFile("scene_gt"));
      continue;
    }
    const json& list = gt[key];
    if (haveInfo && (!info.contains(key) || info[key].size() != list.size()))
      c.add(where + ": " + L.sceneFile("scene_gt_info") + " does not match " + L.sceneFile("scene_gt"));
    PinholeIntrinsics K;
    if (const std::string why = readIntrinsicsJson(cm, K); !why.empty()) {
      c.add(where + ": " + why);
      continue;
    }
    K.width = depth.width;
    K.height = depth.height;
    bool sized = depth.width > 0;
    for (size_t g = 0; g < list.size(); ++g) {
      ++rep.instances;
      const std::string w = where + fmt::format(" gt {}", g);
      const json& e = list[g];
      if (!e.contains("obj_id") || !e["obj_id"].is_number_integer() || e["obj_id"].get<int>() < 1) {
        c.add(w + ": obj_id must be an integer >= 1");
        continue;
      }
      if (!numbers(e.value("cam_R_m2c", json()), 9) || !numbers(e.value("cam_t_m2c", json()), 3)) {
        c.add(w + ": cam_R_m2c (9 numbers) / cam_t_m2c (3 numbers) missing");
        continue;
      }
      Mat3d R;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) R(a, b) = e["cam_R_m2c"][a * 3 + b];
      if ((R * R.transpose() - Mat3d::Identity()).cwiseAbs().maxCoeff() > 1e-4 || std::abs(R.determinant() - 1) > 1e-4) {
        c.add(w + ": cam_R_m2c is not a rotation (orthonormal, det +1)");
        continue;
      }
      const Vec3d t(e["cam_t_m2c"][0], e["cam_t_m2c"][1], e["cam_t_m2c"][2]);
      const int objId = e["obj_id"];
      if (!modelsInfo.contains(std::to_string(objId))) c.add(w + fmt::format(": obj_id {} not in models_info.json", objId));
      if (!full) continue;
      ImageU8 mask, visib;
      try {
        mask = readImageU8(sd / L.folder("mask") / fmt::format("{}_{:06d}.png", imName, g));
        visib = readImageU8(sd / L.folder("mask_visib") / fmt::format("{}_{:06d}.png", imName, g));
      } catch (const std::exception& ex) {
        c.add(w + ": " + ex.what());
        continue;
      }
      if (!sized) K.width = mask.width, K.height = mask.height, sized = true;
      if (mask.width != K.width || mask.height != K.height || visib.width != K.width || visib.height != K.height) {
        c.add(w + fmt::format(": masks are {} x {} / {} x {}, the image {} x {}", mask.width, mask.height, visib.width, visib.height, K.width, K.height));
        continue;
      }
      int64_t nVisib = 0, outside = 0;
      for (size_t p = 0; p < mask.pixels.size(); ++p) {
        nVisib += visib.pixels[p] > 0;
        outside += visib.pixels[p] > 0 && mask.pixels[p] == 0;
      }
      if (outside) c.add(w + fmt::format(": {} mask_visib pixels lie outside mask", outside));
      if (haveInfo && info.contains(key) && g < info[key].size()) {
        const json& gi = info[key][g];
        if (gi.value("px_count_visib", -1) != nVisib)
          c.add(w + fmt::format(": px_count_visib {} but mask_visib has {} pixels", gi.value("px_count_visib", -1), nVisib));
      }
      const auto m = model(objId);
      if (!m) continue;
      const json* bb = haveInfo && info.contains(key) && g < info[key].size() ? &info[key][g] : nullptr;
      ImageU16 noDepth(K.width, K.height, 1, 0);
      checkInstanceGeometry(device, m, R, t, K, mask, visib, depth.width > 0 ? depth : noDepth, depthScale, bb, w, c);
    }
    if (!full) continue;
    if (havePick) {
      if (!pick.contains(key)) c.add(where + ": not in " + L.sceneFile("scene_pick"));
      else checkPickImage(sd, L, imName, pick[key], list, K, depth, depthScale, surfaceOf, where, c);
    }
    // The images themselves: decoded in full (a truncated file fails here), of the masks' size.
    if (expect.rgb) {
      if (!fs::is_regular_file(rgb)) c.add(rgb.string() + ": missing (PBR splits use .jpg, others .png)");
      else checkImageFile(rgb, "RGB", 3, false, K.width, K.height, where, c);
    }
    if (expect.gray) {
      if (!fs::is_regular_file(gray)) c.add(gray.string() + ": missing (grey images are .png or .tif)");
      else checkImageFile(gray, "grey", 1, true, K.width, K.height, where, c);
    }
  }
  json sceneCoco;
  if (!fs::is_regular_file(sd / L.sceneFile("scene_gt_coco"))) c.add(S + "/" + L.sceneFile("scene_gt_coco") + ": missing");
  else loadJson(sd / L.sceneFile("scene_gt_coco"), sceneCoco, c);
  return out;
}

// A rig's sensors image one world: every instance's world pose, worldFromCam * camFromModel,
// must be the same from each sensor (within 0.01 mm and 1e-5 rad).
static void checkOneWorld(const fs::path& sd, const std::vector<BopLayout>& layouts, const std::vector<SensorFiles>& files, Checker& c) {
  auto pose = [](const json& R9, const json& t3) {
    Rigid3d x = Rigid3d::Identity();
    for (int i = 0; i < 9; ++i) x.linear()(i / 3, i % 3) = R9[i].get<double>();
    for (int i = 0; i < 3; ++i) x.translation()[i] = t3[i].get<double>();
    return x;
  };
  for (size_t s = 1; s < files.size(); ++s) {
    if (!files[0].ok || !files[s].ok) continue;
    for (auto it = files[0].cam.begin(); it != files[0].cam.end(); ++it) {
      const std::string key = it.key();
      const json &c0 = it.value(), *cs = files[s].cam.contains(key) ? &files[s].cam[key] : nullptr;
      const std::string where = fmt::format("{} image {}: sensors {} and {}", sd.string(), key, layouts[0].sensor, layouts[s].sensor);
      if (!cs) {
        c.add(where + ": the second has no such image");
        continue;
      }
      if (!files[0].gt.contains(key) || !files[s].gt.contains(key) || !c0.contains("cam_R_w2c") || !cs->contains("cam_R_w2c")) continue;
      const json &g0 = files[0].gt[key], &gs = files[s].gt[key];
      if (g0.size() != gs.size()) {
        c.add(where + fmt::format(": {} and {} instances in scene_gt", g0.size(), gs.size()));
        continue;
      }
      try {
        const Rigid3d w0 = pose(c0["cam_R_w2c"], c0["cam_t_w2c"]).inverse(), ws = pose((*cs)["cam_R_w2c"], (*cs)["cam_t_w2c"]).inverse();
        for (size_t g = 0; g < g0.size(); ++g) {
          const Rigid3d a = w0 * pose(g0[g]["cam_R_m2c"], g0[g]["cam_t_m2c"]), b = ws * pose(gs[g]["cam_R_m2c"], gs[g]["cam_t_m2c"]);
          const double dt = (a.translation() - b.translation()).norm();
          const double dr = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
          if (g0[g].value("obj_id", -1) != gs[g].value("obj_id", -2) || dt > 0.01 || dr > 1e-5) {
            c.add(where + fmt::format(": gt {} is not one object in one world (obj_id {} / {}, world poses {:.4f} mm and {:.2e} rad apart)", g,
                                      g0[g].value("obj_id", -1), gs[g].value("obj_id", -1), dt, dr));
            break;
          }
        }
      } catch (const std::exception&) {
        continue;  // malformed entries: reported by the per-sensor checks
      }
    }
  }
}

ValidationReport validateBopDataset(const fs::path& root, size_t maxProblems, int imageStride, int sceneStride) {
  imageStride = std::max(1, imageStride);
  sceneStride = std::max(1, sceneStride);
  ValidationReport rep;
  Checker c{rep, maxProblems};
  if (!looksLikeBopRoot(root)) {
    c.add(notABopRoot(root));
    return rep;
  }
  json modelsInfo;
  loadJson(root / "models" / "models_info.json", modelsInfo, c);
  std::map<int, std::shared_ptr<const Model>> models;
  std::function<std::shared_ptr<const Model>(int)> model = [&](int id) -> std::shared_ptr<const Model> {
    auto it = models.find(id);
    if (it != models.end()) return it->second;
    const fs::path p = root / "models" / fmt::format("obj_{:06d}.ply", id);
    std::shared_ptr<const Model> m;
    try {
      m = std::make_shared<const Model>(loadModel(p, {}));
    } catch (const std::exception& e) {
      c.add(p.string() + ": " + e.what());
    }
    return models[id] = m;
  };
  checkSymmetries(root, modelsInfo, model, c);
  json record;
  readJsonFile(root / "binsynth_dataset.json", record);
  std::map<int, std::shared_ptr<const PartSurface>> surfaces;
  SurfaceOf surfaceOf = [&](int id) -> std::shared_ptr<const PartSurface> {
    auto it = surfaces.find(id);
    if (it != surfaces.end()) return it->second;
    const auto m = model(id);
    return surfaces[id] = m ? makePartSurface(*m) : nullptr;
  };
  std::vector<fs::path> splits;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(root, ec))
    if (e.is_directory() && e.path().filename() != "models" && e.path().filename() != "models_eval") splits.push_back(e.path());
  std::sort(splits.begin(), splits.end());
  if (splits.empty()) c.add(root.string() + ": no split folder (e.g. train_pbr/)");
  checkRootFiles(root, splits, c);
  checkSceneCount(root, c);
  EmbreeDevice device;
  for (const fs::path& split : splits) {
    const bool pbr = split.filename().string().find("pbr") != std::string::npos;
    std::vector<fs::path> scenes;
    for (const auto& e : fs::directory_iterator(split, ec))
      if (e.is_directory()) scenes.push_back(e.path());
    std::sort(scenes.begin(), scenes.end());
    for (const fs::path& sd : scenes) {
      ++rep.scenes;
      // The sensors binsynth's record names, else those the folder holds.
      std::vector<BopLayout> layouts = record.is_object() ? datasetLayouts(record) : sceneLayouts(sd);
      if (layouts.empty()) layouts.push_back({});
      std::vector<SensorFiles> files;
      for (const BopLayout& L : layouts)
        files.push_back(checkSensorFiles(sd, L, pbr, expectedImages(record, sd, L), modelsInfo, model, surfaceOf, device, imageStride, rep, c));
      checkOneWorld(sd, layouts, files, c);
      // binsynth's scenes: the render meshes' overlaps, re-measured from scene_gt and the models.
      if ((rep.scenes - 1) % sceneStride == 0 && files[0].ok) {
        const PileCheck pile = checkPile(sd, files[0].cam, files[0].gt, surfaceOf);
        rep.pilesChecked += pile.recorded;
        for (const std::string& p : pile.problems) c.add(p);
      }
    }
  }
  return rep;
}

}  // namespace binsynth
