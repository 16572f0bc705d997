#pragma once
// A YAML node that remembers where it came from, so that every error names the file, the line,
// the column and the dotted field path ("scene.yaml:12:7: camera.intrinsics.fx: must be > 0").
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <array>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"

namespace binsynth {

class YamlNode {
 public:
  YamlNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string path);

  // Parses a file; syntax errors become InputError with file:line:column.
  static YamlNode loadFile(const std::filesystem::path& file);
  static YamlNode loadString(const std::string& text, const std::string& name);
  // A tree built in memory (the Python API's edited configs): no line positions, so errors name
  // `name` and the field path. Relative paths resolve against name's folder, as for a file.
  static YamlNode fromTree(const YAML::Node& tree, const std::string& name);

  const std::string& file() const { return *file_; }
  const std::string& path() const { return path_; }
  std::string where() const;  // "file:line:col: path"
  [[noreturn]] void fail(const std::string& message) const;

  bool isMap() const { return node_.IsMap(); }
  bool isSequence() const { return node_.IsSequence(); }
  bool isScalar() const { return node_.IsScalar(); }
  size_t size() const { return node_.size(); }

  bool has(const std::string& key) const;
  YamlNode operator[](const std::string& key) const;  // required key
  std::optional<YamlNode> optional(const std::string& key) const;
  YamlNode at(size_t i) const;                         // sequence element
  std::vector<std::string> keys() const;

  // Rejects keys not in `allowed`, naming the first unknown one and the allowed set.
  void allowOnly(const std::vector<std::string>& allowed, const std::string& context = "") const;
  // Requires this node to be a map (or a sequence) or fails naming the field.
  void expectMap() const;
  void expectSequence() const;

  double asDouble() const;
  int64_t asInt() const;
  int64_t asIntIn(int64_t lo, int64_t hi) const;  // an integer in [lo, hi]
  double asDoubleIn(double lo, double hi) const;  // a number in [lo, hi]
  bool asBool() const;
  std::string asString() const;
  std::vector<double> asDoubles(size_t expectedCount) const;  // 0 = any length
  template <size_t N> std::array<double, N> asDoubleArray() const {
    const auto v = asDoubles(N);
    std::array<double, N> a{};
    for (size_t i = 0; i < N; ++i) a[i] = v[i];
    return a;
  }

  // Convenience: value of an optional key or a default.
  double getDouble(const std::string& key, double fallback) const;
  int64_t getInt(const std::string& key, int64_t fallback) const;
  // An integer in [lo, hi], or the fallback when the key is absent.
  int64_t getIntIn(const std::string& key, int64_t fallback, int64_t lo, int64_t hi) const;
  double getDoubleIn(const std::string& key, double fallback, double lo, double hi) const;
  bool getBool(const std::string& key, bool fallback) const;
  std::string getString(const std::string& key, const std::string& fallback) const;

  const YAML::Node& raw() const { return node_; }
  // The tree as JSON (scalars as their YAML text, mappings with sorted keys): a canonical record
  // of what the file said.
  nlohmann::json toJson() const;

 private:
  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
  int line_ = -1, col_ = -1;  // of this node, or of the parent map when the key is absent
};

}  // namespace binsynth
