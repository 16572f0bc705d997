// Pose hypotheses: depth images of a model at N poses, and their depth-error scores.
#include <fmt/format.h>

#include "assets/model_loader.h"
#include "render/pose_render.h"
#include "python/bindings.h"

namespace binsynth::py {

namespace {

struct PyModel {
  std::shared_ptr<const PoseRenderer> renderer;
};

PyModel loadPyModel(const std::string& path, const std::string& units) {
  ModelLoadOptions o;
  try {
    o.units = parseLengthUnit(units);
  } catch (const std::exception&) {
    throw pyb::value_error("units: must be mm, cm or m, got '" + units + "'");
  }
  auto model = std::make_shared<const Model>(loadModel(path, o));
  return {std::make_shared<const PoseRenderer>(model)};
}

PyModel modelArg(const pyb::object& m) {
  if (pyb::isinstance<PyModel>(m)) return m.cast<PyModel>();
  if (pyb::isinstance<pyb::str>(m) || pyb::hasattr(m, "__fspath__")) return loadPyModel(pyb::str(pyb::module_::import("os").attr("fspath")(m)), "mm");
  throw pyb::type_error("model: must be a binsynth.Model or a mesh path, got " + pyb::str(pyb::type::of(m)).cast<std::string>());
}

// A float64 ndarray of `arg` (a TypeError naming it when it is not numeric).
pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast> numeric(const pyb::object& o, const char* name) {
  pyb::object np = pyb::module_::import("numpy");
  pyb::array a;
  try {
    a = np.attr("asarray")(o);
  } catch (const pyb::error_already_set&) {
    throw pyb::type_error(std::string(name) + ": not convertible to a numeric array");
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') throw pyb::type_error(fmt::format("{}: must be numeric, got dtype {}", name, pyb::str(a.dtype()).cast<std::string>()));
  return pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast>(a);
}

// K (3, 3) and the image size (W, H).
PinholeIntrinsics intrinsicsArg(const pyb::object& K, const pyb::object& size) {
  const auto k = numeric(K, "K");
  if (k.ndim() != 2 || k.shape(0) != 3 || k.shape(1) != 3) throw pyb::value_error("K: must be a 3x3 matrix");
  const auto r = k.unchecked<2>();
  if (r(0, 1) != 0 || r(1, 0) != 0 || r(2, 0) != 0 || r(2, 1) != 0 || r(2, 2) != 1)
    throw pyb::value_error("K: must be [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] (no skew)");
  PinholeIntrinsics in;
  in.fx = r(0, 0), in.fy = r(1, 1), in.cx = r(0, 2), in.cy = r(1, 2);
  if (!pyb::isinstance<pyb::sequence>(size) || pyb::len(size) != 2) throw pyb::type_error("size: must be (width, height)");
  const pyb::sequence s = size;
  for (int i = 0; i < 2; ++i)
    if (!pyb::isinstance<pyb::int_>(s[i]) && !PyIndex_Check(pyb::object(s[i]).ptr())) throw pyb::type_error("size: width and height must be ints");
  int64_t wh[2];
  for (int i = 0; i < 2; ++i) {
    int overflow = 0;
    wh[i] = PyLong_AsLongLongAndOverflow(pyb::int_(pyb::object(s[i])).ptr(), &overflow);
    if (overflow || wh[i] < 1 || wh[i] > 16384) throw pyb::value_error("size: width and height must be in [1, 16384]");
  }
  in.width = static_cast<int>(wh[0]), in.height = static_cast<int>(wh[1]);
  const std::string problem = intrinsicsProblem(in);
  if (!problem.empty()) throw pyb::value_error("K/size: " + problem);
  return in;
}

// An (N, 4, 4) array, one (R, t) pair, or a sequence of (R, t) pairs.
std::vector<Rigid3d> posesArg(const pyb::object& poses) {
  std::vector<Rigid3d> out;
  auto add = [&](const Mat3d& R, const Vec3d& t, size_t i) {
    const std::string problem = rigidPoseProblem(R, t);
    if (!problem.empty()) throw pyb::value_error(fmt::format("poses[{}]: {}", i, problem));
    Rigid3d p = Rigid3d::Identity();
    p.linear() = R, p.translation() = t;
    out.push_back(p);
  };
  if (pyb::isinstance<pyb::array>(poses)) {
    const auto a = numeric(poses, "poses");
    if (a.ndim() != 3 || a.shape(1) != 4 || a.shape(2) != 4) throw pyb::value_error("poses: an array must be (N, 4, 4)");
    const auto r = a.unchecked<3>();
    for (pyb::ssize_t i = 0; i < a.shape(0); ++i) {
      Mat3d R;
      Vec3d t;
      for (int y = 0; y < 3; ++y) {
        for (int x = 0; x < 3; ++x) R(y, x) = r(i, y, x);
        t[y] = r(i, y, 3);
      }
      if (r(i, 3, 0) != 0 || r(i, 3, 1) != 0 || r(i, 3, 2) != 0 || r(i, 3, 3) != 1) throw pyb::value_error(fmt::format("poses[{}]: the last row must be [0, 0, 0, 1]", i));
      add(R, t, static_cast<size_t>(i));
    }
    return out;
  }
  if (!pyb::isinstance<pyb::sequence>(poses) || pyb::isinstance<pyb::str>(poses)) throw pyb::type_error("poses: an (N, 4, 4) array or a sequence of (R, t) pairs");
  size_t i = 0;
  for (const auto& item : poses) {
    if (!pyb::isinstance<pyb::sequence>(item) || pyb::len(item) != 2) throw pyb::type_error(fmt::format("poses[{}]: must be an (R, t) pair", i));
    const pyb::sequence pair = pyb::reinterpret_borrow<pyb::sequence>(item);
    const auto R = numeric(pair[0], "poses R"), t = numeric(pair[1], "poses t");
    if (R.ndim() != 2 || R.shape(0) != 3 || R.shape(1) != 3) throw pyb::value_error(fmt::format("poses[{}]: R must be 3x3", i));
    if (t.size() != 3) throw pyb::value_error(fmt::format("poses[{}]: t must have 3 entries (mm)", i));
    Mat3d Rm;
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x) Rm(y, x) = R.at(y, x);
    add(Rm, Vec3d(t.data()[0], t.data()[1], t.data()[2]), i++);
  }
  return out;
}

}  // namespace

void bindPose(pyb::module_& m) {
  pyb::class_<PyModel>(m, "Model", "A mesh loaded once, with its BVH, for render_depth and score_poses")
      .def(pyb::init(&loadPyModel), pyb::arg("path"), pyb::arg("units") = "mm")
      .def_property_readonly("source", [](const PyModel& p) { return p.renderer->model().source; })
      .def_property_readonly("triangles", [](const PyModel& p) { return p.renderer->model().triangleCount(); })
      .def("__repr__", [](const PyModel& p) { return fmt::format("<binsynth.Model {} ({} triangles)>", p.renderer->model().source, p.renderer->model().triangleCount()); });

  m.def("render_depth", [](const pyb::object& model, const pyb::object& poses, const pyb::object& K, const pyb::object& size, const pyb::object& threads) {
    const PyModel pm = modelArg(model);
    const std::vector<Rigid3d> p = posesArg(poses);
    const PinholeIntrinsics k = intrinsicsArg(K, size);
    pyb::array_t<float> out({static_cast<pyb::ssize_t>(p.size()), static_cast<pyb::ssize_t>(k.height), static_cast<pyb::ssize_t>(k.width)});
    float* data = out.mutable_data();
    const auto arena = makeArena(threads);
    inArena(*arena, [&] { pm.renderer->renderDepths(p, k, data); });
    return out;
  }, pyb::arg("model"), pyb::arg("poses"), pyb::arg("K"), pyb::arg("size"), pyb::arg("threads") = pyb::none(),
     "(N, H, W) float32 depth in mm (0 where the model is not hit) of the model at each camera-from-model pose");

  m.def("_score_poses", [](const pyb::object& observed, const pyb::object& mask, const pyb::object& model, const pyb::object& poses, const pyb::object& K,
                           double margin, const pyb::object& threads) {
    if (!pyb::isinstance<pyb::array>(observed)) throw pyb::type_error("observed_depth: must be a numpy array (H, W), mm");
    const pyb::array obs = observed;
    if (obs.dtype().kind() != 'f' && obs.dtype().kind() != 'u' && obs.dtype().kind() != 'i') throw pyb::type_error("observed_depth: must be numeric (mm)");
    if (obs.ndim() != 2) throw pyb::value_error("observed_depth: must be 2-D (H, W)");
    if (!pyb::isinstance<pyb::array>(mask)) throw pyb::type_error("predicted_mask: must be a numpy array (H, W)");
    const pyb::array msk = mask;
    if (msk.dtype().kind() != 'b' && msk.dtype().kind() != 'u' && msk.dtype().kind() != 'i') throw pyb::type_error("predicted_mask: must be bool or integer");
    if (msk.ndim() != 2 || msk.shape(0) != obs.shape(0) || msk.shape(1) != obs.shape(1)) throw pyb::value_error("predicted_mask: must have observed_depth's shape");
    if (!(margin > 0) || !std::isfinite(margin)) throw pyb::value_error("margin_mm: must be finite and > 0");
    const PyModel pm = modelArg(model);
    const std::vector<Rigid3d> p = posesArg(poses);
    const PinholeIntrinsics k = intrinsicsArg(K, pyb::make_tuple(obs.shape(1), obs.shape(0)));
    const pyb::array_t<float, pyb::array::c_style | pyb::array::forcecast> depth(obs);
    const pyb::array_t<uint8_t, pyb::array::c_style | pyb::array::forcecast> m01(pyb::module_::import("numpy").attr("not_equal")(msk, 0));
    const std::vector<PoseScore> s = [&] {
      const auto arena = makeArena(threads);
      return inArena(*arena, [&] { return pm.renderer->score(depth.data(), m01.data(), p, k, margin); });
    }();
    pyb::array_t<double> e(s.size()), mean(s.size()), overlap(s.size());
    pyb::array_t<int64_t> n(s.size()), sil(s.size());
    for (size_t i = 0; i < s.size(); ++i) e.mutable_at(i) = s[i].e, mean.mutable_at(i) = s[i].mean, overlap.mutable_at(i) = s[i].overlap, n.mutable_at(i) = s[i].n, sil.mutable_at(i) = s[i].silhouette;
    pyb::dict d;
    d["e"] = e, d["n"] = n, d["mean"] = mean, d["overlap"] = overlap, d["silhouette"] = sil;
    return d;
  }, pyb::arg("observed_depth"), pyb::arg("predicted_mask"), pyb::arg("model"), pyb::arg("poses"), pyb::arg("K"), pyb::arg("margin_mm"),
     pyb::arg("threads") = pyb::none());
}

}  // namespace binsynth::py
