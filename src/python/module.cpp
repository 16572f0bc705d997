// binsynth._binsynth: the compiled half of the Python package (src/python/binsynth/ is the rest).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <thread>

#include "core/error.h"
#include "python/bindings.h"

namespace binsynth::py {

std::shared_ptr<tbb::task_arena> makeArena(const pyb::object& threads) {
  int n = 0;
  if (!threads.is_none()) {
    if (!pyb::isinstance<pyb::int_>(threads) || pyb::isinstance<pyb::bool_>(threads)) throw pyb::type_error("threads: must be an int or None");
    n = threads.cast<int>();
    if (n < 0 || n > 1024) throw pyb::value_error("threads: must be in [0, 1024] (0 or None = every core)");
  }
  if (n == 0) n = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::make_shared<tbb::task_arena>(n);
}

pyb::object toPython(const nlohmann::json& j) { return pyb::module_::import("json").attr("loads")(j.dump()); }

}  // namespace binsynth::py

PYBIND11_MODULE(_binsynth, m) {
  namespace pyb = pybind11;
  m.doc() = "binsynth's C++ engine (use the binsynth package, docs/python.md)";
  // Bad input (a config, a path, an option) as the CLI reports it: one line with file:line:col.
  pyb::register_exception<binsynth::InputError>(m, "ConfigError", PyExc_ValueError);
  // Log lines to stderr, warnings and errors only unless asked (binsynth.set_log_level).
  if (!spdlog::get("binsynth")) {
    auto logger = spdlog::stderr_color_mt("binsynth");
    spdlog::set_default_logger(logger);
    spdlog::set_pattern("[%H:%M:%S] %^%l%$ %v");
    spdlog::set_level(spdlog::level::warn);
  }
  m.def("set_log_level", [](const std::string& level) {
    const auto l = spdlog::level::from_str(level);
    if (l == spdlog::level::off && level != "off") throw pyb::value_error("level: one of trace, debug, info, warn, error, off");
    spdlog::set_level(l);
  }, pyb::arg("level"), "binsynth's log level: trace, debug, info, warn (default), error, off");
  m.attr("__version__") = BINSYNTH_VERSION;
  binsynth::py::bindConfig(m);
  binsynth::py::bindGenerator(m);
  binsynth::py::bindPose(m);
}
