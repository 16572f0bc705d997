#include "config/yaml_node.h"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <fstream>
#include <sstream>

namespace binsynth {

YamlNode::YamlNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
  const YAML::Mark m = node_.Mark();
  if (m.line >= 0) {
    line_ = m.line + 1;
    col_ = m.column + 1;
  }
}

static std::string markText(const std::string& name, const YAML::Mark& m) {
  return m.line >= 0 ? name + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) : name;
}

// YAML allows a key twice and yaml-cpp keeps the first value: a silent wrong config. Keys must be
// plain scalars (a mistyped flow mapping can make a key a mapping).
// Aliases are shared nodes that every walk expands: a few lines of nested aliases ("billion
// laughs") expand to 10^9 nodes. The walk stops past kMaxYamlNodes.
constexpr size_t kMaxYamlNodes = 1'000'000;

static void checkKeys(const YAML::Node& n, const std::string& name, size_t& visited) {
  if (++visited > kMaxYamlNodes)
    throw InputError(markText(name, n.Mark()) + ": the YAML expands to more than 10^6 nodes (nested aliases?)");
  if (n.IsMap()) {
    std::map<std::string, YAML::Mark> seen;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) throw InputError(markText(name, kv.first.Mark()) + ": a key is not a plain name (a mistyped flow mapping?)");
      const std::string key = kv.first.Scalar();
      const auto [it, fresh] = seen.emplace(key, kv.first.Mark());
      if (!fresh)
        throw InputError(markText(name, kv.first.Mark()) + ": key '" + key + "' appears twice in one mapping (first at line " +
                         std::to_string(it->second.line + 1) + ")");
      checkKeys(kv.second, name, visited);
    }
  } else if (n.IsSequence()) {
    for (const auto& e : n) checkKeys(e, name, visited);
  }
}

static YamlNode parseOrThrow(const std::string& text, const std::string& name) {
  auto file = std::make_shared<const std::string>(name);
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsDefined() || root.IsNull()) throw InputError(name + ": the file is empty; expected a YAML mapping");
    size_t visited = 0;
    checkKeys(root, name, visited);
    return YamlNode(root, file, "");
  } catch (const YAML::ParserException& e) {
    throw InputError(markText(name, e.mark) + ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(markText(name, e.mark) + ": YAML error: " + e.msg);
  }
}

YamlNode YamlNode::loadFile(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw InputError(file.string() + ": is a folder, not a YAML file");
  const auto st = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(st)) throw InputError(file.string() + ": cannot open the file (does it exist and is it readable?)");
  // A FIFO would block forever and /dev/zero never ends: only regular files, of a sane size.
  if (!std::filesystem::is_regular_file(st)) throw InputError(file.string() + ": is not a regular file (a pipe or a device?)");
  constexpr std::uintmax_t kMaxBytes = 16u << 20;
  if (std::filesystem::file_size(file, ec) > kMaxBytes) throw InputError(file.string() + ": is over 16 MiB; a config is a few KB");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open the file (does it exist and is it readable?)");
  std::string text(kMaxBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  if (text.size() > kMaxBytes) throw InputError(file.string() + ": is over 16 MiB; a config is a few KB");
  return parseOrThrow(text, file.string());
}

YamlNode YamlNode::loadString(const std::string& text, const std::string& name) { return parseOrThrow(text, name); }

YamlNode YamlNode::fromTree(const YAML::Node& tree, const std::string& name) {
  if (!tree.IsDefined() || tree.IsNull()) throw InputError(name + ": the config is empty; expected a mapping");
  size_t visited = 0;
  checkKeys(tree, name, visited);
  return YamlNode(tree, std::make_shared<const std::string>(name), "");
}

std::string YamlNode::where() const {
  std::string s = *file_;
  if (line_ > 0) s += ":" + std::to_string(line_) + ":" + std::to_string(col_);
  if (!path_.empty()) s += ": " + path_;
  return s;
}

void YamlNode::fail(const std::string& message) const { throw InputError(where() + ": " + message); }

static std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

bool YamlNode::has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined(); }

YamlNode YamlNode::operator[](const std::string& key) const {
  expectMap();
  YAML::Node child = node_[key];
  if (!child.IsDefined()) fail("missing required key '" + key + "'");
  return YamlNode(child, file_, join(path_, key));
}

std::optional<YamlNode> YamlNode::optional(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return (*this)[key];
}

YamlNode YamlNode::at(size_t i) const {
  expectSequence();
  return YamlNode(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
}

std::vector<std::string> YamlNode::keys() const {
  expectMap();
  std::vector<std::string> out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

void YamlNode::allowOnly(const std::vector<std::string>& allowed, const std::string& context) const {
  expectMap();
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    bool ok = false;
    for (const auto& a : allowed) ok = ok || key == a;
    if (!ok) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      YamlNode keyNode(kv.first, file_, join(path_, key));
      keyNode.fail("unknown key '" + key + "'" + context + " (allowed here: " + list + ")");
    }
  }
}

void YamlNode::expectMap() const {
  if (!node_.IsMap()) fail("expected a mapping (key: value pairs)");
}
void YamlNode::expectSequence() const {
  if (!node_.IsSequence()) fail("expected a list");
}

double YamlNode::asDouble() const {
  if (!node_.IsScalar()) fail("expected a number");
  double v;
  if (!YAML::convert<double>::decode(node_, v)) fail("expected a number, got '" + node_.Scalar() + "'");
  if (!std::isfinite(v)) fail("expected a finite number, got '" + node_.Scalar() + "'");
  return v;
}

int64_t YamlNode::asInt() const {
  if (!node_.IsScalar()) fail("expected an integer");
  int64_t v;
  if (!YAML::convert<int64_t>::decode(node_, v)) fail("expected an integer, got '" + node_.Scalar() + "'");
  return v;
}

int64_t YamlNode::asIntIn(int64_t lo, int64_t hi) const {
  const int64_t v = asInt();
  if (v < lo || v > hi) fail("must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(v));
  return v;
}

double YamlNode::asDoubleIn(double lo, double hi) const {
  const double v = asDouble();
  if (!(v >= lo && v <= hi)) fail(fmt::format("must be in [{}, {}], got {}", lo, hi, v));
  return v;
}

bool YamlNode::asBool() const {
  if (!node_.IsScalar()) fail("expected true or false");
  bool v;
  if (!YAML::convert<bool>::decode(node_, v)) fail("expected true or false, got '" + node_.Scalar() + "'");
  return v;
}

std::string YamlNode::asString() const {
  if (!node_.IsScalar()) fail("expected a string");
  return node_.Scalar();
}

std::vector<double> YamlNode::asDoubles(size_t expectedCount) const {
  if (!node_.IsSequence()) fail(expectedCount ? "expected a list of " + std::to_string(expectedCount) + " numbers" : "expected a list of numbers");
  if (expectedCount && node_.size() != expectedCount)
    fail("expected " + std::to_string(expectedCount) + " numbers, got " + std::to_string(node_.size()));
  std::vector<double> out;
  for (size_t i = 0; i < node_.size(); ++i) out.push_back(at(i).asDouble());
  return out;
}

double YamlNode::getDouble(const std::string& key, double fallback) const { return has(key) ? (*this)[key].asDouble() : fallback; }
int64_t YamlNode::getInt(const std::string& key, int64_t fallback) const { return has(key) ? (*this)[key].asInt() : fallback; }
int64_t YamlNode::getIntIn(const std::string& key, int64_t fallback, int64_t lo, int64_t hi) const {
  return has(key) ? (*this)[key].asIntIn(lo, hi) : fallback;
}
double YamlNode::getDoubleIn(const std::string& key, double fallback, double lo, double hi) const {
  return has(key) ? (*this)[key].asDoubleIn(lo, hi) : fallback;
}
bool YamlNode::getBool(const std::string& key, bool fallback) const { return has(key) ? (*this)[key].asBool() : fallback; }
std::string YamlNode::getString(const std::string& key, const std::string& fallback) const {
  return has(key) ? (*this)[key].asString() : fallback;
}

static nlohmann::json toJsonTree(const YAML::Node& n) {
  if (n.IsMap()) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& kv : n) j[kv.first.as<std::string>()] = toJsonTree(kv.second);
    return j;
  }
  if (n.IsSequence()) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& v : n) j.push_back(toJsonTree(v));
    return j;
  }
  if (n.IsScalar()) return n.Scalar();
  return nullptr;
}

nlohmann::json YamlNode::toJson() const { return toJsonTree(node_); }

}  // namespace binsynth
