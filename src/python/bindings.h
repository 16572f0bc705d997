#pragma once
// The Python module's pieces (one file each): config, generator (scenes and views), pose
// hypotheses. A thin layer over binsynth_core; nothing below src/python/ knows Python.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <tbb/task_arena.h>

#include "config/dataset_config.h"

namespace binsynth::py {
namespace pyb = pybind11;

// A parsed, validated dataset config and the material folders its presets came from.
struct ConfigHandle {
  std::shared_ptr<const DatasetConfig> cfg;
  std::vector<std::filesystem::path> materialDirs;
  std::string source;  // the file, or "<file> (edited)"
};

// A thread budget of its own (threads <= 0: every core): work runs in it with the GIL released.
std::shared_ptr<tbb::task_arena> makeArena(const pyb::object& threads);
template <class F>
auto inArena(tbb::task_arena& arena, F&& f) {
  pyb::gil_scoped_release release;
  return arena.execute(std::forward<F>(f));
}

pyb::object toPython(const nlohmann::json& j);
// A read-only array over memory owned by `owner` (kept alive by the array).
template <class T, class Owner>
pyb::array viewArray(const std::shared_ptr<Owner>& owner, const T* data, std::vector<pyb::ssize_t> shape) {
  auto* keep = new std::shared_ptr<const void>(owner);
  pyb::capsule base(keep, [](void* p) { delete static_cast<std::shared_ptr<const void>*>(p); });
  pyb::array a(pyb::dtype::of<T>(), std::move(shape), {}, data, base);
  a.attr("setflags")(pyb::arg("write") = false);
  return a;
}

void bindConfig(pyb::module_& m);
void bindGenerator(pyb::module_& m);
void bindPose(pyb::module_& m);

}  // namespace binsynth::py
