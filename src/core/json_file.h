#pragma once
// Reading an optional JSON file: false when it is absent or not valid JSON.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace binsynth {

inline bool readJsonFile(const std::filesystem::path& file, nlohmann::json& j) {
  std::ifstream in(file);
  if (!in) return false;
  try {
    j = nlohmann::json::parse(in);
    return true;
  } catch (...) {
    return false;
  }
}

}  // namespace binsynth
