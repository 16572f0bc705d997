// The config layer: YAML files as Python data, and their validation by the CLI's own parser.
#include <charconv>
#include <cmath>
#include <cstring>

#include "config/material_library.h"
#include "config/yaml_node.h"
#include "python/bindings.h"

namespace binsynth::py {
namespace fs = std::filesystem;

namespace {

// A YAML scalar as Python: quoted stays a string; plain scalars resolve as YAML 1.2's core schema
// (null, true/false, integers, floats, .inf/.nan), else a string.
pyb::object scalarToPython(const YAML::Node& n) {
  const std::string& s = n.Scalar();
  if (n.Tag() == "!") return pyb::str(s);
  if (s == "~" || s == "null" || s == "Null" || s == "NULL") return pyb::none();
  if (s == "true" || s == "True" || s == "TRUE") return pyb::bool_(true);
  if (s == "false" || s == "False" || s == "FALSE") return pyb::bool_(false);
  int64_t i = 0;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  const char* ib = (b != e && *b == '+') ? b + 1 : b;
  if (auto [p, ec] = std::from_chars(ib, e, i); ec == std::errc() && p == e && ib != e) return pyb::int_(i);
  if (s == ".inf" || s == ".Inf" || s == "+.inf") return pyb::float_(INFINITY);
  if (s == "-.inf" || s == "-.Inf") return pyb::float_(-INFINITY);
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return pyb::float_(NAN);
  double d = 0;
  if (auto [p, ec] = std::from_chars(ib, e, d); ec == std::errc() && p == e && ib != e) return pyb::float_(d);
  return pyb::str(s);
}

pyb::object yamlToPython(const YAML::Node& n) {
  if (n.IsMap()) {
    pyb::dict d;
    for (const auto& kv : n) d[pyb::str(kv.first.Scalar())] = yamlToPython(kv.second);
    return std::move(d);
  }
  if (n.IsSequence()) {
    pyb::list l;
    for (const auto& e : n) l.append(yamlToPython(e));
    return std::move(l);
  }
  if (n.IsNull()) return pyb::none();
  return scalarToPython(n);
}

std::string floatText(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return pyb::repr(pyb::float_(v)).cast<std::string>();
}

// Python data as a YAML tree; `path` names the field in a TypeError.
YAML::Node pythonToYaml(const pyb::handle& o, const std::string& path) {
  if (pyb::isinstance<pyb::dict>(o)) {
    YAML::Node n(YAML::NodeType::Map);
    for (const auto& kv : pyb::reinterpret_borrow<pyb::dict>(o)) {
      if (!pyb::isinstance<pyb::str>(kv.first)) throw pyb::type_error("config: " + path + (path.empty() ? "" : ".") + "<key>: keys must be str, got " +
                                                                      pyb::str(pyb::type::of(kv.first)).cast<std::string>());
      const std::string key = kv.first.cast<std::string>();
      n[key] = pythonToYaml(kv.second, path.empty() ? key : path + "." + key);
    }
    return n;
  }
  if (pyb::isinstance<pyb::list>(o) || pyb::isinstance<pyb::tuple>(o)) {
    YAML::Node n(YAML::NodeType::Sequence);
    size_t i = 0;
    for (const auto& e : o) n.push_back(pythonToYaml(e, path + "[" + std::to_string(i++) + "]"));
    return n;
  }
  if (o.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (pyb::isinstance<pyb::bool_>(o) || (pyb::hasattr(o, "dtype") && pyb::str(o.attr("dtype")).cast<std::string>() == "bool"))
    return YAML::Node(o.cast<bool>() ? "true" : "false");
  if (pyb::isinstance<pyb::str>(o)) return YAML::Node(o.cast<std::string>());
  if (PyIndex_Check(o.ptr())) return YAML::Node(pyb::str(pyb::int_(pyb::reinterpret_borrow<pyb::object>(o))).cast<std::string>());
  if (PyFloat_Check(o.ptr()) || pyb::hasattr(o, "__float__")) return YAML::Node(floatText(o.cast<double>()));
  if (pyb::isinstance<pyb::float_>(o)) return YAML::Node(floatText(o.cast<double>()));
  throw pyb::type_error("config: " + path + ": a " + pyb::str(pyb::type::of(o)).cast<std::string>() +
                        " is not a config value (dict, list, str, int, float, bool or None)");
}

}  // namespace

void bindConfig(pyb::module_& m) {
  pyb::class_<ConfigHandle>(m, "_ParsedConfig", "A validated dataset config (C++ side)")
      .def_property_readonly("source", [](const ConfigHandle& c) { return c.source; })
      .def_property_readonly("scenes", [](const ConfigHandle& c) { return c.cfg->scenes; })
      .def_property_readonly("views", [](const ConfigHandle& c) { return c.cfg->views; })
      .def_property_readonly("first_scene", [](const ConfigHandle& c) { return c.cfg->firstScene; })
      .def_property_readonly("seed", [](const ConfigHandle& c) { return c.cfg->seed; });
  m.def("_load_yaml", [](const std::string& path) { return yamlToPython(YamlNode::loadFile(path).raw()); }, pyb::arg("path"),
        "A YAML file as Python data (ConfigError with file:line:col on a syntax error)");
  m.def("_parse_config_file", [](const std::string& path) {
    ConfigHandle h;
    h.materialDirs = configMaterialDirs(path);
    h.cfg = std::make_shared<const DatasetConfig>(parseDatasetConfig(path, h.materialDirs));
    h.source = path;
    return h;
  }, pyb::arg("path"));
  m.def("_parse_config_tree", [](const pyb::object& tree, const std::string& name, const std::string& baseFile) {
    if (!pyb::isinstance<pyb::dict>(tree)) throw pyb::type_error("config: must be a mapping (dict), got " + pyb::str(pyb::type::of(tree)).cast<std::string>());
    const YAML::Node node = pythonToYaml(tree, "");
    ConfigHandle h;
    h.materialDirs = configMaterialDirs(baseFile);
    // Named after the file it was loaded from: its folder resolves relative paths.
    h.cfg = std::make_shared<const DatasetConfig>(parseDatasetConfig(YamlNode::fromTree(node, name), h.materialDirs));
    h.source = name;
    return h;
  }, pyb::arg("tree"), pyb::arg("name"), pyb::arg("base_file"));
}

}  // namespace binsynth::py
