#include "jobs/dataset_report.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_file.h"
#include "core/math.h"
#include "dataset/bop_layout.h"
#include "dataset/bop_validator.h"
#include "dataset/camera_json.h"
#include "image/draw.h"
#include "image/image_io.h"
#include "jobs/report_plots.h"

namespace binsynth {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct InstanceRef {
  int objId = 0;
  Mat3d R = Mat3d::Identity();
  Vec3d t = Vec3d::Zero();
  double visibFract = -1;  // -1: no scene_gt_info
  std::array<int, 4> bboxVisib{0, 0, 0, 0}, bboxObj{0, 0, 0, 0};
};

struct ViewRef {
  fs::path sceneDir;
  BopLayout layout;  // the sensor's file names
  std::string split;
  int scene = 0, image = 0;
  PinholeIntrinsics camera;  // cam_K and cam_dist
  double depthScale = 1;
  bool hasCamPose = false;
  Vec3d camCentre = Vec3d::Zero();
  std::vector<InstanceRef> instances;
};

struct Label {
  double x = 0, y = 0;  // percent of the image
  int gt = 0, objId = 0;
};

struct ViewResult {
  bool ok = false;
  int width = 0, height = 0;
  std::vector<Label> labels;
  std::vector<double> depthMm;  // a subsample of the valid depth values
  std::string note;             // what was missing
  bool pick = false;            // a pick-label image was drawn
};

// Every view of every scene of every split (folders holding scene folders with scene_gt.json).
std::vector<ViewRef> indexDataset(const fs::path& root, int& scenes) {
  std::vector<ViewRef> views;
  std::vector<fs::path> splits;
  for (const auto& e : fs::directory_iterator(root))
    if (e.is_directory() && e.path().filename() != "models" && e.path().filename() != "models_eval") splits.push_back(e.path());
  std::sort(splits.begin(), splits.end());
  for (const fs::path& split : splits) {
    std::vector<fs::path> dirs;
    for (const auto& e : fs::directory_iterator(split))
      if (e.is_directory() && !sceneLayouts(e.path()).empty()) dirs.push_back(e.path());
    std::sort(dirs.begin(), dirs.end());
    for (const fs::path& sd : dirs) {
      bool counted = false;
      for (const BopLayout& L : sceneLayouts(sd)) {
      json gt, cam, info;
      if (!readJsonFile(sd / L.sceneFile("scene_gt"), gt) || !readJsonFile(sd / L.sceneFile("scene_camera"), cam)) continue;
      const bool haveInfo = readJsonFile(sd / L.sceneFile("scene_gt_info"), info);
      scenes += !counted;
      counted = true;
      std::vector<std::pair<int, std::string>> keys;
      for (auto it = gt.begin(); it != gt.end(); ++it) keys.emplace_back(std::atoi(it.key().c_str()), it.key());
      std::sort(keys.begin(), keys.end());
      for (const auto& [im, key] : keys) {
        if (!cam.contains(key)) continue;
        ViewRef v;
        v.sceneDir = sd, v.layout = L, v.split = split.filename().string(), v.scene = std::atoi(sd.filename().c_str()), v.image = im;
        const json& c = cam[key];
        if (!readIntrinsicsJson(c, v.camera).empty()) continue;  // validation reports it
        v.depthScale = c.value("depth_scale", 1.0);
        if (c.contains("cam_R_w2c") && c.contains("cam_t_w2c")) {
          Mat3d R;
          for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = c["cam_R_w2c"][i].get<double>();
          const Vec3d t(c["cam_t_w2c"][0].get<double>(), c["cam_t_w2c"][1].get<double>(), c["cam_t_w2c"][2].get<double>());
          v.hasCamPose = true, v.camCentre = -R.transpose() * t;
        }
        const json& list = gt[key];
        for (size_t g = 0; g < list.size(); ++g) {
          InstanceRef in;
          in.objId = list[g].value("obj_id", 0);
          for (int i = 0; i < 9; ++i) in.R(i / 3, i % 3) = list[g]["cam_R_m2c"][i].get<double>();
          for (int i = 0; i < 3; ++i) in.t[i] = list[g]["cam_t_m2c"][i].get<double>();
          if (haveInfo && info.contains(key) && g < info[key].size()) {
            const json& gi = info[key][g];
            in.visibFract = gi.value("visib_fract", -1.0);
            if (gi.contains("bbox_visib")) in.bboxVisib = gi["bbox_visib"].get<std::array<int, 4>>();
            if (gi.contains("bbox_obj")) in.bboxObj = gi["bbox_obj"].get<std::array<int, 4>>();
          }
          v.instances.push_back(in);
        }
        views.push_back(std::move(v));
      }
      }
    }
  }
  return views;
}

// The view's colour image, else its grey one (16-bit grey shown by its top byte), as RGB.
ImageU8 readRgb(const ViewRef& v, std::string& note) {
  for (const auto& [kind, ext] : std::vector<std::pair<std::string, std::string>>{{"rgb", ".jpg"}, {"rgb", ".png"}, {"gray", ".png"}, {"gray", ".tif"}}) {
    const fs::path f = v.sceneDir / v.layout.folder(kind) / (fmt::format("{:06d}", v.image) + ext);
    if (!fs::is_regular_file(f)) continue;
    ImageU8 img;
    try {
      img = readImageU8(f);
    } catch (const InputError&) {
      const ImageU16 wide = readImageU16(f);
      img = ImageU8(wide.width, wide.height, wide.channels);
      for (size_t i = 0; i < wide.pixels.size(); ++i) img.pixels[i] = static_cast<uint8_t>(wide.pixels[i] >> 8);
    }
    if (img.channels == 3) return img;
    ImageU8 rgb(img.width, img.height, 3);
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        for (int c = 0; c < 3; ++c) rgb.at(x, y, c) = img.at(x, y, std::min(c, img.channels - 1));
    return rgb;
  }
  note += "no rgb or gray image; ";
  return {};
}

// The pose axes of every instance (x red, y green, z blue; length `axisMm` of its model).
void drawAxes(ImageU8& img, const ViewRef& v, const std::map<int, double>& diameters) {
  for (const InstanceRef& in : v.instances) {
    const auto d = diameters.find(in.objId);
    const double len = d != diameters.end() ? 0.4 * d->second : 20.0;
    auto project = [&](const Vec3d& pModel) {
      return v.camera.project(in.R * pModel + in.t);  // through the lens, as the image
    };
    if (in.t.z() <= 1e-6) continue;
    const Vec2d o = project(Vec3d::Zero());
    const Rgb8 colours[3] = {{230, 30, 30}, {30, 200, 30}, {40, 80, 255}};
    for (int a = 0; a < 3; ++a) {
      const Vec3d e = Vec3d::Unit(a) * len;
      if ((in.R * e + in.t).z() <= 1e-6) continue;
      const Vec2d p = project(e);
      drawLine(img, o.x(), o.y(), p.x(), p.y(), colours[a], 2);
    }
  }
}

// The view's pick labels (scene_pick), when the dataset has them: free parts' visible masks
// outlined in green (others in grey), suction points as crosses coloured by seal, grasps as the
// line between the jaws. False without a scene_pick entry for the view.
bool drawPick(ImageU8& img, const ViewRef& v) {
  json pick;
  if (!readJsonFile(v.sceneDir / v.layout.sceneFile("scene_pick"), pick)) return false;
  const std::string key = std::to_string(v.image);
  if (!pick.contains(key) || !pick[key].is_array()) return false;
  const json& list = pick[key];
  const std::string im = fmt::format("{:06d}", v.image);
  for (size_t g = 0; g < list.size(); ++g) {
    const fs::path visib = v.sceneDir / v.layout.folder("mask_visib") / fmt::format("{}_{:06d}.png", im, g);
    if (fs::is_regular_file(visib)) drawOutline(img, readImageU8(visib), list[g].value("free", false) ? Rgb8{40, 230, 60} : Rgb8{120, 120, 120});
  }
  auto project = [&](const json& p, Vec2d& uv) {
    const Vec3d q(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    if (!(q.z() > 1e-6)) return false;
    uv = v.camera.project(q);
    return true;
  };
  for (const json& e : list) {
    for (const json& gr : e.value("grasps", json::array())) {
      const Vec3d c(gr["center"][0].get<double>(), gr["center"][1].get<double>(), gr["center"][2].get<double>());
      const Vec3d x(gr["R"][0].get<double>(), gr["R"][3].get<double>(), gr["R"][6].get<double>());
      const double w = gr.value("width", 0.0);
      const Vec3d a = c - 0.5 * w * x, b = c + 0.5 * w * x;
      if (a.z() > 1e-6 && b.z() > 1e-6) {
        const Vec2d pa = v.camera.project(a), pb = v.camera.project(b);
        drawLine(img, pa.x(), pa.y(), pb.x(), pb.y(), {250, 210, 30}, 1);
      }
    }
    for (const json& s : e.value("suction", json::array())) {
      Vec2d uv;
      if (!project(s["point"], uv)) continue;
      const Rgb8 col = colormap(s.value("seal", 0.0));
      drawLine(img, uv.x() - 2, uv.y(), uv.x() + 2, uv.y(), col, 1);
      drawLine(img, uv.x(), uv.y() - 2, uv.x(), uv.y() + 2, col, 1);
    }
  }
  return true;
}

ViewResult renderView(const ViewRef& v, const fs::path& out, const std::string& name, const std::map<int, double>& diameters) {
  ViewResult r;
  ImageU8 rgb = readRgb(v, r.note);
  if (rgb.width == 0) return r;
  r.width = rgb.width, r.height = rgb.height;
  writeJpeg(out / (name + "_rgb.jpg"), rgb, 90);
  ImageU8 overlay = rgb, axes = rgb;
  const std::string im = fmt::format("{:06d}", v.image);
  std::vector<ImageU8> amodals;
  for (size_t g = 0; g < v.instances.size(); ++g) {
    const Rgb8 c = paletteColor(static_cast<int>(g));
    const fs::path visib = v.sceneDir / v.layout.folder("mask_visib") / fmt::format("{}_{:06d}.png", im, g),
                   amodal = v.sceneDir / v.layout.folder("mask") / fmt::format("{}_{:06d}.png", im, g);
    if (fs::is_regular_file(visib)) {
      const ImageU8 m = readImageU8(visib);
      blendMask(overlay, m, c, 0.45);
      double sx = 0, sy = 0, n = 0;
      for (int y = 0; y < m.height; ++y)
        for (int x = 0; x < m.width; ++x)
          if (m.at(x, y)) sx += x, sy += y, ++n;
      if (n > 0) r.labels.push_back({100.0 * (sx / n + 0.5) / r.width, 100.0 * (sy / n + 0.5) / r.height, static_cast<int>(g), v.instances[g].objId});
    }
    amodals.push_back(fs::is_regular_file(amodal) ? readImageU8(amodal) : ImageU8());
  }
  // Outlines and boxes over all the masks, so that no later mask fades them.
  for (size_t g = 0; g < v.instances.size(); ++g) {
    const Rgb8 c = paletteColor(static_cast<int>(g));
    drawOutline(overlay, amodals[g], c);
    const auto& b = v.instances[g].bboxVisib;
    if (b[2] > 0 && b[3] > 0) drawRect(overlay, b[0], b[1], b[2], b[3], c);
  }
  drawAxes(axes, v, diameters);
  ImageU8 pickImage = rgb;
  r.pick = drawPick(pickImage, v);
  if (r.pick) writePng(out / (name + "_pick.png"), pickImage, 1);
  writePng(out / (name + "_overlay.png"), overlay, 1);
  writeJpeg(out / (name + "_axes.jpg"), axes, 90);
  fs::path depthFile = v.sceneDir / v.layout.folder("depth") / (im + ".png");
  if (!fs::is_regular_file(depthFile)) depthFile.replace_extension(".tif");
  if (fs::is_regular_file(depthFile)) {
    const ImageU16 d = readImageU16(depthFile);
    std::vector<uint16_t> valid;
    for (uint16_t x : d.pixels)
      if (x) valid.push_back(x);
    std::sort(valid.begin(), valid.end());
    const double lo = valid.empty() ? 0 : valid[valid.size() / 100], hi = valid.empty() ? 1 : valid[valid.size() - 1 - valid.size() / 100];
    writePng(out / (name + "_depth.png"), colorizeDepth(d, lo, hi), 1);
    for (size_t i = 0; i < valid.size(); i += std::max<size_t>(1, valid.size() / 2000)) r.depthMm.push_back(valid[i] * v.depthScale);
  } else {
    r.note += "no depth; ";
  }
  r.ok = true;
  return r;
}

std::map<int, double> diametersOf(const fs::path& root) {
  std::map<int, double> d;
  json info;
  if (readJsonFile(root / "models" / "models_info.json", info))
    for (auto it = info.begin(); it != info.end(); ++it) d[std::atoi(it.key().c_str())] = it.value().value("diameter", 50.0);
  return d;
}

std::string plotsHtml(const std::vector<ViewRef>& views, const std::vector<ViewResult>& sampled, const fs::path& out) {
  std::vector<double> perImage, visib, depth;
  std::map<int, double> perObject;
  std::vector<std::pair<double, double>> cams;
  for (const ViewRef& v : views) {
    perImage.push_back(static_cast<double>(v.instances.size()));
    for (const InstanceRef& in : v.instances) {
      perObject[in.objId] += 1;
      if (in.visibFract >= 0) visib.push_back(in.visibFract);
    }
    if (v.hasCamPose) cams.emplace_back(v.camCentre.x(), v.camCentre.y());
  }
  for (const ViewResult& r : sampled) depth.insert(depth.end(), r.depthMm.begin(), r.depthMm.end());
  const double maxInst = perImage.empty() ? 1 : *std::max_element(perImage.begin(), perImage.end());
  std::vector<std::pair<std::string, double>> bars;
  for (const auto& [id, n] : perObject) bars.emplace_back(fmt::format("obj {}", id), n);
  std::vector<std::pair<std::string, std::string>> plots = {
      {"instances_per_image.svg", svgHistogram("Instances per image", "instances", perImage, 0, maxInst + 1, std::min(40, static_cast<int>(maxInst) + 1))},
      {"per_object.svg", svgBars("Instances per object", bars)}};
  if (!visib.empty()) plots.push_back({"visib_fract.svg", svgHistogram("visib_fract", "visible fraction", visib, 0, 1, 20)});
  if (!depth.empty()) {
    const auto [lo, hi] = std::minmax_element(depth.begin(), depth.end());
    plots.push_back({"depth.svg", svgHistogram("Depth in the sampled views", "depth (mm)", depth, *lo, *hi, 30)});
  }
  if (!cams.empty()) plots.push_back({"cameras.svg", svgScatter("Camera positions from above", "x (mm)", "y (mm)", cams, true)});
  std::string html = "<h2>Statistics</h2><div class=\"plots\">";
  for (const auto& [file, svg] : plots) {
    writeTextFileAtomically(out / "plots" / file, svg);
    html += fmt::format("<img src=\"plots/{}\" alt=\"{}\">", file, file);
  }
  return html + "</div>\n";
}

std::string viewsHtml(const std::vector<ViewRef>& views, const std::vector<size_t>& pick, const std::vector<ViewResult>& res) {
  std::string grid = "<h2>Sampled views</h2><div class=\"grid\">", detail;
  for (size_t i = 0; i < pick.size(); ++i) {
    const ViewRef& v = views[pick[i]];
    const std::string name = fmt::format("v{:03d}", i),
                      caption = fmt::format("{} scene {:06d} image {:06d}{}", v.split, v.scene, v.image, v.layout.label());
    if (!res[i].ok) {
      grid += fmt::format("<div class=\"tile missing\">{}<br>{}</div>", escapeXml(caption), escapeXml(res[i].note));
      continue;
    }
    grid += fmt::format("<a class=\"tile\" href=\"#{0}\"><img src=\"views/{0}_overlay.png\" alt=\"{1}\"><span>{1}</span></a>", name, escapeXml(caption));
    std::string labels;
    for (const Label& l : res[i].labels)
      labels += fmt::format("<span class=\"id\" style=\"left:{:.2f}%;top:{:.2f}%\" title=\"gt {} obj {}\">{}</span>", l.x, l.y, l.gt, l.objId, l.gt);
    detail += fmt::format(
        "<section id=\"{0}\"><h3>{1} ({2} instances)</h3><div class=\"row\"><figure><img src=\"views/{0}_rgb.jpg\"><figcaption>RGB</figcaption></figure>"
        "<figure><div class=\"lab\"><img src=\"views/{0}_overlay.png\">{3}</div><figcaption>visible masks (gt index), amodal outlines, bbox_visib</figcaption></figure>"
        "<figure><img src=\"views/{0}_axes.jpg\"><figcaption>pose axes from scene_gt and cam_K (x red, y green, z blue)</figcaption></figure>"
        "{4}{6}</div>{5}</section>\n",
        name, escapeXml(caption), v.instances.size(), labels,
        res[i].depthMm.empty() ? "" : fmt::format("<figure><img src=\"views/{}_depth.png\"><figcaption>depth (1st-99th percentile)</figcaption></figure>", name),
        res[i].note.empty() ? "" : "<p class=\"note\">" + escapeXml(res[i].note) + "</p>",
        !res[i].pick ? ""
                     : fmt::format("<figure><img src=\"views/{}_pick.png\"><figcaption>pick labels: free parts outlined green, suction points "
                                   "(colour: seal), grasps (yellow: between the jaws)</figcaption></figure>",
                                   name));
  }
  return grid + "</div>\n" + detail;
}

std::string validationHtml(const fs::path& root, int images, const ReportOptions& o, ReportStats& st) {
  if (o.validateImages <= 0) return "<h2>Validation</h2><p>skipped (--validate 0)</p>\n";
  // Images in full; render-mesh overlaps (the dearest check) on about one scene in ten of them.
  const int stride = std::max(1, (images + o.validateImages - 1) / o.validateImages);
  const int piles = std::max(1, o.validateImages / 10), sceneStride = std::max(1, (st.scenes + piles - 1) / piles);
  const ValidationReport v = validateBopDataset(root, 50, stride, sceneStride);
  st.validated = true, st.valid = v.ok();
  std::string html = fmt::format("<h2>Validation</h2><p class=\"{}\">{}: {} scenes, {} images, {} instances; files, masks and geometry checked on {} images "
                                 "({}), render-mesh overlaps on {} scenes, keys and poses on all. <code>binsynth validate</code> checks every image.</p>",
                                 v.ok() ? "ok" : "bad", v.ok() ? "valid" : fmt::format("{} problem(s)", v.problems.size()), v.scenes, v.images,
                                 v.instances, v.imagesChecked, stride == 1 ? std::string("all") : fmt::format("one in {}", stride), v.pilesChecked);
  if (!v.ok()) {
    html += "<ul>";
    for (const std::string& p : v.problems) html += "<li>" + escapeXml(p) + "</li>";
    html += "</ul>";
  }
  return html + "\n";
}

const char* kStyle =
    "body{font-family:sans-serif;margin:1.5em;color:#222}h1{margin-bottom:0}.grid{display:flex;flex-wrap:wrap;gap:8px}"
    ".tile{width:240px;font-size:11px;color:#333;text-decoration:none}.tile img{width:240px;display:block;border:1px solid #ccc}"
    ".missing{height:120px;background:#fee}.plots img{margin:4px;border:1px solid #ddd}.row{display:flex;flex-wrap:wrap;gap:8px}"
    "figure{margin:0;flex:1 1 300px;max-width:480px}figure img{width:100%;display:block}figcaption{font-size:11px;color:#555}"
    ".lab{position:relative}.id{position:absolute;transform:translate(-50%,-50%);font-size:10px;font-weight:bold;color:#fff;"
    "background:rgba(0,0,0,.6);padding:0 2px;border-radius:3px}.ok{color:#070}.bad{color:#a00}pre{background:#f6f6f6;padding:8px;overflow:auto;max-height:30em}";

}  // namespace

ReportStats writeDatasetReport(const fs::path& root, const fs::path& out, const ReportOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  ReportStats st;
  std::vector<ViewRef> views = indexDataset(root, st.scenes);
  if (views.empty())
    throw InputError(root.string() + ": not a BOP dataset root (no split folder with scene folders holding scene_gt.json and scene_camera.json, "
                                     "e.g. train_pbr/000000/)");
  st.images = static_cast<int>(views.size());
  for (const ViewRef& v : views) st.instances += static_cast<int>(v.instances.size());
  std::vector<size_t> pick;
  const size_t n = std::min<size_t>(views.size(), static_cast<size_t>(std::max(1, o.views)));
  for (size_t i = 0; i < n; ++i) pick.push_back(i * views.size() / n);
  st.sampled = static_cast<int>(n);
  ensureDirectory(out / "views");
  ensureDirectory(out / "plots");
  const std::map<int, double> diameters = diametersOf(root);
  std::vector<ViewResult> res(n);
  tbb::parallel_for(size_t(0), n, [&](size_t i) { res[i] = renderView(views[pick[i]], out / "views", fmt::format("v{:03d}", i), diameters); });
  json record;
  const bool ours = readJsonFile(root / "binsynth_dataset.json", record);
  std::string html = fmt::format("<!doctype html><html><head><meta charset=\"utf-8\"><title>{0}</title><style>{1}</style></head><body><h1>{0}</h1>"
                                 "<p>{2} scenes, {3} images, {4} instances; {5} views sampled evenly.</p>\n",
                                 escapeXml(fs::absolute(root).string()), kStyle, st.scenes, st.images, st.instances, n);
  html += validationHtml(root, st.images, o, st);
  html += plotsHtml(views, res, out);
  html += viewsHtml(views, pick, res);
  html += ours ? "<h2>Settings (binsynth_dataset.json)</h2><pre>" + escapeXml(record.dump(2)) + "</pre>\n" : "<h2>Settings</h2><p>no binsynth_dataset.json</p>\n";
  writeTextFileAtomically(out / "index.html", html + "</body></html>\n");
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

}  // namespace binsynth
