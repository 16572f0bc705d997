// The scene layer: Generator -> Scene (a settled pile) -> views rendered lazily, as numpy arrays
// over the frames' own memory; and generate() / write_bop(), the CLI's writers.
#include <fmt/format.h>

#include <mutex>

#include "core/error.h"
#include "dataset/gt_info.h"
#include "jobs/generate_job.h"
#include "python/bindings.h"

namespace binsynth::py {
namespace fs = std::filesystem;

namespace {

struct PyGenerator {
  std::shared_ptr<const SceneProducer> producer;
  std::shared_ptr<tbb::task_arena> arena;
};

// A produced scene and the views rendered so far (each rendered once, on first use).
struct PyScene {
  std::shared_ptr<const SceneProducer> producer;
  std::shared_ptr<tbb::task_arena> arena;
  std::shared_ptr<ProducedScene> scene;
  std::vector<std::shared_ptr<const SensorFrame>> frames;  // view v, sensor i at v * sensors + i
  std::mutex m;
  int views() const { return producer->views(); }
  std::shared_ptr<const SensorFrame> frame(int v, int sensor = 0) {  // called with the GIL released
    std::lock_guard<std::mutex> lock(m);
    std::shared_ptr<const SensorFrame>& f = frames[static_cast<size_t>(v) * producer->sensors() + sensor];
    if (!f) f = std::make_shared<const SensorFrame>(arena->execute([&] { return producer->frame(*scene, v, sensor); }));
    return f;
  }
};

struct PyView {
  std::shared_ptr<PyScene> scene;
  std::shared_ptr<const SensorFrame> f;
};

struct PyViews {
  std::shared_ptr<PyScene> scene;
};

int viewIndex(const PyScene& s, pyb::ssize_t v) {
  const auto n = static_cast<pyb::ssize_t>(s.views());
  if (v < 0) v += n;
  if (v < 0 || v >= n) throw pyb::index_error(fmt::format("view {}: the scene has views 0-{}", v, n - 1));
  return static_cast<int>(v);
}

// A sensor by its name or its index in the rig.
int sensorIndex(const PyScene& s, const pyb::object& sensor) {
  const std::vector<SensorSpec>& rig = s.producer->config().rig;
  if (pyb::isinstance<pyb::str>(sensor)) {
    const std::string name = sensor.cast<std::string>();
    for (size_t i = 0; i < rig.size(); ++i)
      if (rig[i].name == name) return static_cast<int>(i);
    std::string names;
    for (const SensorSpec& r : rig) names += (names.empty() ? "" : ", ") + ("'" + r.name + "'");
    throw pyb::key_error(fmt::format("sensor '{}': the rig has {}", name, names));
  }
  if (!pyb::isinstance<pyb::int_>(sensor) || pyb::isinstance<pyb::bool_>(sensor)) throw pyb::type_error("sensor: a name (str) or an index (int)");
  const int i = sensor.cast<int>();
  if (i < 0 || i >= static_cast<int>(rig.size())) throw pyb::index_error(fmt::format("sensor {}: the rig has sensors 0-{}", i, rig.size() - 1));
  return i;
}

PyView viewOf(const std::shared_ptr<PyScene>& s, pyb::ssize_t v, int sensor = 0) {
  const int i = viewIndex(*s, v);
  std::shared_ptr<const SensorFrame> f;
  {
    pyb::gil_scoped_release release;
    f = s->frame(i, sensor);
  }
  return {s, f};
}

const SensorSpec& specOf(const PyView& v) { return v.scene->producer->config().rig[v.f->sensor]; }

pyb::array mat3(const Mat3d& m) {
  pyb::array_t<double> a({3, 3});
  auto r = a.mutable_unchecked<2>();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m(i, j);
  return std::move(a);
}

pyb::array vec3(const Vec3d& v) {
  pyb::array_t<double> a(3);
  for (int i = 0; i < 3; ++i) a.mutable_at(i) = v[i];
  return std::move(a);
}

// Per pixel, the scene_gt index of the visible annotated instance, -1 elsewhere.
pyb::array instanceIds(const PyView& v) {
  const GroundTruth& gt = v.f->gt;
  std::vector<int32_t> toGt(v.scene->scene->scene.instances.size(), -1);
  for (size_t g = 0; g < v.f->labels.annotated.size(); ++g) toGt[v.f->labels.annotated[g].instance] = static_cast<int32_t>(g);
  pyb::array_t<int32_t> a({gt.height, gt.width});
  int32_t* out = a.mutable_data();
  for (size_t p = 0; p < gt.instance.size(); ++p) out[p] = gt.instance[p] < 0 ? -1 : toGt[gt.instance[p]];
  return std::move(a);
}

// (N, H, W) bool: the annotated instances' visible masks (as mask_visib/) or amodal ones (mask/).
pyb::array instanceMasks(const PyView& v, bool amodal) {
  const GroundTruth& gt = v.f->gt;
  const auto& ann = v.f->labels.annotated;
  pyb::array_t<bool> a({static_cast<pyb::ssize_t>(ann.size()), static_cast<pyb::ssize_t>(gt.height), static_cast<pyb::ssize_t>(gt.width)});
  bool* out = a.mutable_data();
  const size_t image = static_cast<size_t>(gt.width) * gt.height;
  for (size_t g = 0; g < ann.size(); ++g) {
    const ImageU8 m = amodal ? amodalMaskImage(gt, ann[g].instance) : visibleMaskImage(v.f->labels.visible[ann[g].instance], gt.width, gt.height);
    for (size_t p = 0; p < image; ++p) out[g * image + p] = m.pixels[p] != 0;
  }
  return std::move(a);
}

pyb::list gtList(const PyView& v) {
  pyb::list l;
  for (const InstanceLabel& a : v.f->labels.annotated) {
    pyb::dict d;
    d["obj_id"] = a.objId;
    d["cam_R_m2c"] = mat3(a.camFromModel.linear());
    d["cam_t_m2c"] = vec3(a.camFromModel.translation());
    d["bbox_obj"] = pyb::make_tuple(a.info.bboxObj.x, a.info.bboxObj.y, a.info.bboxObj.w, a.info.bboxObj.h);
    d["bbox_visib"] = pyb::make_tuple(a.info.bboxVisib.x, a.info.bboxVisib.y, a.info.bboxVisib.w, a.info.bboxVisib.h);
    d["px_count_all"] = a.info.pxCountAll;
    d["px_count_valid"] = a.info.pxCountValid;
    d["px_count_visib"] = a.info.pxCountVisib;
    d["visib_fract"] = a.info.visibFract;
    l.append(d);
  }
  return l;
}

std::optional<uint64_t> seedOf(const pyb::object& seed) {
  if (seed.is_none()) return std::nullopt;
  if (!pyb::isinstance<pyb::int_>(seed) || pyb::isinstance<pyb::bool_>(seed)) throw pyb::type_error("seed: must be an int or None");
  const pyb::int_ s(seed);
  if (s < pyb::int_(0) || s > pyb::int_(INT64_MAX)) throw pyb::value_error("seed: must be in [0, 2^63 - 1]");
  return s.cast<uint64_t>();
}

std::shared_ptr<const DatasetConfig> withSeed(const ConfigHandle& c, const pyb::object& seed) {
  const std::optional<uint64_t> s = seedOf(seed);
  if (!s) return c.cfg;
  auto cfg = std::make_shared<DatasetConfig>(*c.cfg);
  cfg->seed = *s;
  return cfg;
}

pyb::dict statsDict(const StageSeconds& st) {
  pyb::dict d;
  d["scenes"] = st.scenes, d["images"] = st.images, d["skipped"] = st.skipped, d["claimed_elsewhere"] = st.claimedElsewhere;
  d["coco_written"] = st.cocoWritten, d["incomplete"] = st.incomplete;
  d["seconds"] = pyb::dict(pyb::arg("physics") = st.physics, pyb::arg("bvh") = st.bvh, pyb::arg("ground_truth") = st.groundTruth,
                           pyb::arg("render") = st.render, pyb::arg("sensor") = st.sensor, pyb::arg("encode_write") = st.encodeWrite);
  return d;
}

}  // namespace

void bindGenerator(pyb::module_& m) {
  pyb::class_<PyView>(m, "View", "One view of a scene, rendered on first access (arrays are read-only views of its memory)")
      .def_property_readonly("scene_id", [](const PyView& v) { return v.f->scene; })
      .def_property_readonly("view_id", [](const PyView& v) { return v.f->view; })
      .def_property_readonly("sensor", [](const PyView& v) { return specOf(v).name; }, "the rig sensor's name ('' without a rig)")
      .def_property_readonly("rgb", [](const PyView& v) -> pyb::object {
        const ImageU8& im = v.f->rgb;
        if (im.pixels.empty()) return pyb::none();
        return viewArray(v.f, im.pixels.data(), {im.height, im.width, im.channels});
      }, "(H, W, 3) uint8 sRGB, what rgb/ gets; None for a sensor without the rgb modality")
      .def_property_readonly("gray", [](const PyView& v) -> pyb::object {
        if (!v.f->gray16.pixels.empty()) return viewArray(v.f, v.f->gray16.pixels.data(), {v.f->gray16.height, v.f->gray16.width});
        if (!v.f->gray.pixels.empty()) return viewArray(v.f, v.f->gray.pixels.data(), {v.f->gray.height, v.f->gray.width});
        return pyb::none();
      }, "(H, W) uint8 or uint16 grey (sRGB curve), what gray/ gets; None for a sensor without the gray modality")
      .def_property_readonly("depth", [](const PyView& v) -> pyb::object {
        if (v.f->depth.pixels.empty()) return pyb::none();
        return viewArray(v.f, v.f->depth.pixels.data(), {v.f->depth.height, v.f->depth.width});
      }, "(H, W) float32 mm, 0 = no depth: what depth/ gets (the sensor model's, or the exact depth); None without the depth modality")
      .def_property_readonly("depth_gt", [](const PyView& v) { return viewArray(v.f, v.f->gt.depth.data(), {v.f->gt.height, v.f->gt.width}); },
                             "(H, W) float32 mm: the exact depth (0 where nothing is hit)")
      .def_property_readonly("normals", [](const PyView& v) {
        static_assert(sizeof(Vec3f) == 3 * sizeof(float), "Vec3f is three packed floats");
        return viewArray(v.f, v.f->gt.normal.empty() ? nullptr : v.f->gt.normal[0].data(), {v.f->gt.height, v.f->gt.width, 3});
      }, "(H, W, 3) float32 unit normals in the camera frame, 0 where nothing is hit")
      .def_property_readonly("instance_ids", &instanceIds, "(H, W) int32: the gt index of the instance each pixel shows first, -1 elsewhere")
      .def_property_readonly("masks_visib", [](const PyView& v) { return instanceMasks(v, false); }, "(N, H, W) bool: mask_visib/ of the gt instances")
      .def("masks", [](const PyView& v) { return instanceMasks(v, true); }, "(N, H, W) bool: the amodal masks (mask/) of the gt instances")
      .def_property_readonly("cam_K", [](const PyView& v) { return mat3(v.f->camera.intrinsics.K()); })
      .def_property_readonly("cam_R_w2c", [](const PyView& v) { return mat3(v.f->camera.camFromWorld().linear()); })
      .def_property_readonly("cam_t_w2c", [](const PyView& v) { return vec3(v.f->camera.camFromWorld().translation()); })
      .def_property_readonly("depth_scale", [](const PyView& v) { return specOf(v).depthScale; })
      .def_property_readonly("gt", &gtList, "scene_gt and scene_gt_info of each annotated instance: a list of dicts")
      .def_property_readonly("pick", [](const PyView& v) -> pyb::object { return v.f->pick.is_null() ? pyb::none() : toPython(v.f->pick); },
                             "this image's scene_pick entry (docs/pick.md), aligned with gt; None without pick: in the config")
      .def("__repr__", [](const PyView& v) {
        const std::string& name = specOf(v).name;
        return fmt::format("<binsynth.View scene {} view {}{}>", v.f->scene, v.f->view, name.empty() ? "" : " sensor " + name);
      });

  pyb::class_<PyViews>(m, "Views", "The views of a scene: views[v] renders view v (the rig's first sensor) on first access")
      .def("__len__", [](const PyViews& v) { return v.scene->views(); })
      .def("__getitem__", [](const PyViews& v, pyb::ssize_t i) { return viewOf(v.scene, i); });

  pyb::class_<PyScene, std::shared_ptr<PyScene>>(m, "Scene", "A settled pile with its look, lights and cameras")
      .def_property_readonly("id", [](const PyScene& s) { return s.scene->id; })
      .def_property_readonly("views", [](const std::shared_ptr<PyScene>& s) { return PyViews{s}; })
      .def_property_readonly("sensors", [](const PyScene& s) {
        std::vector<std::string> names;
        for (const SensorSpec& r : s.producer->config().rig) names.push_back(r.name);
        return names;
      }, "the rig's sensor names ([''] without a rig)")
      .def("view", [](const std::shared_ptr<PyScene>& s, pyb::ssize_t v, const pyb::object& sensor) { return viewOf(s, v, sensorIndex(*s, sensor)); },
           pyb::arg("v"), pyb::arg("sensor") = 0, "View v as rig sensor `sensor` (a name or an index) sees it, rendered on first access")
      .def_property_readonly("obj_ids", [](const PyScene& s) {
        std::vector<int> ids;
        for (const Instance& i : s.scene->scene.instances)
          if (i.annotated) ids.push_back(i.objId);
        return ids;
      }, "obj_id of each annotated instance, in gt order")
      .def_property_readonly("records", [](const PyScene& s) {
        pyb::dict d;
        d["physics"] = toPython(s.scene->physicsRecord);
        return d;
      }, "The scene's own records: records['physics'] is scene_physics.json")
      .def("__repr__", [](const PyScene& s) { return fmt::format("<binsynth.Scene {}: {} parts, {} views>", s.scene->id, s.scene->pile.parts.size(), s.views()); });

  pyb::class_<PyGenerator>(m, "_Generator")
      .def(pyb::init([](const ConfigHandle& c, const pyb::object& seed, const pyb::object& threads) {
        const std::shared_ptr<const DatasetConfig> cfg = withSeed(c, seed);
        PyGenerator g;
        g.arena = makeArena(threads);
        g.producer = inArena(*g.arena, [&] { return std::make_shared<const SceneProducer>(*cfg, ProducerOptions{c.materialDirs, defaultCacheDir()}); });
        return g;
      }), pyb::arg("config"), pyb::arg("seed") = pyb::none(), pyb::arg("threads") = pyb::none())
      .def_property_readonly("scene_ids", [](const PyGenerator& g) {
        std::vector<int> ids;
        for (int k = 0; k < g.producer->config().scenes; ++k) ids.push_back(g.producer->config().firstScene + k);
        return ids;
      })
      .def_property_readonly("seed", [](const PyGenerator& g) { return g.producer->config().seed; })
      .def("scene", [](const PyGenerator& g, int k) {
        const DatasetConfig& cfg = g.producer->config();
        if (k < cfg.firstScene || k >= cfg.firstScene + cfg.scenes)
          throw pyb::index_error(fmt::format("scene {}: the config has scenes {}-{}", k, cfg.firstScene, cfg.firstScene + cfg.scenes - 1));
        auto s = std::make_shared<PyScene>();
        s->producer = g.producer;
        s->arena = g.arena;
        s->scene = inArena(*g.arena, [&] { return std::shared_ptr<ProducedScene>(g.producer->scene(k)); });
        s->frames.resize(static_cast<size_t>(cfg.views) * cfg.rig.size());
        return s;
      }, pyb::arg("k"), "Scene id k (first_scene + index), settled as generate settles it");

  m.def("_write_bop", [](const std::shared_ptr<PyScene>& s, const std::string& out, bool overwrite) {
    pyb::gil_scoped_release release;
    const StageSeconds st = s->arena->execute([&] {
      return writeProducedScene(*s->producer, *s->scene, out, [&](int v, int sensor) { return s->frame(v, sensor); }, overwrite);
    });
    pyb::gil_scoped_acquire acquire;
    return statsDict(st);
  }, pyb::arg("scene"), pyb::arg("out"), pyb::arg("overwrite") = false);

  m.def("_generate", [](const ConfigHandle& c, const std::string& out, const pyb::object& seed, int shardIndex, int shardCount,
                        const pyb::object& onlyScene, const pyb::object& threads, bool overwrite) {
    if (out.empty()) throw pyb::value_error("out: must not be empty");
    const std::shared_ptr<const DatasetConfig> cfg = withSeed(c, seed);
    GenerateOptions opts;
    opts.shardIndex = shardIndex, opts.shardCount = shardCount;
    if (!onlyScene.is_none()) opts.onlyScene = onlyScene.cast<int>();
    opts.overwrite = overwrite;
    opts.producer = {c.materialDirs, defaultCacheDir()};
    const auto arena = makeArena(threads);
    const StageSeconds st = inArena(*arena, [&] { return runGenerate(*cfg, out, opts); });
    return statsDict(st);
  }, pyb::arg("config"), pyb::arg("out"), pyb::arg("seed"), pyb::arg("shard_index"), pyb::arg("shard_count"), pyb::arg("only_scene"),
     pyb::arg("threads"), pyb::arg("overwrite"));
}

}  // namespace binsynth::py
