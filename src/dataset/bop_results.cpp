#include "dataset/bop_results.h"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "render/pose_render.h"

namespace binsynth {

namespace {

// Splits on commas, remembering each field's 1-based column.
std::vector<std::pair<std::string, int>> splitFields(const std::string& line) {
  std::vector<std::pair<std::string, int>> f;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    f.emplace_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start), static_cast<int>(start) + 1);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return f;
}

std::vector<double> numbers(const std::string& text, const std::string& where, size_t expected) {
  std::istringstream in(text);
  std::vector<double> v;
  std::string tok;
  while (in >> tok) {
    double x = 0;
    const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), x);
    if (ec != std::errc() || end != tok.data() + tok.size() || !std::isfinite(x)) throw InputError(where + ": '" + tok + "' is not a finite number");
    v.push_back(x);
  }
  if (v.size() != expected) throw InputError(fmt::format("{}: {} numbers, expected {}", where, v.size(), expected));
  return v;
}

}  // namespace

std::vector<BopResult> readBopResults(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw InputError(file.string() + ": cannot open the file (does it exist and is it a file?)");
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open the file");
  std::vector<BopResult> out;
  std::string line;
  int lineNo = 0;
  static const char* names[] = {"scene_id", "im_id", "obj_id", "score", "R", "t", "time"};
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (line.rfind("scene_id", 0) == 0) continue;  // header
    const auto fields = splitFields(line);
    const std::string at = fmt::format("{}:{}", file.string(), lineNo);
    if (fields.size() != 7) throw InputError(fmt::format("{}:1: {} fields, expected 7 (scene_id,im_id,obj_id,score,R,t,time)", at, fields.size()));
    auto where = [&](int i) { return fmt::format("{}:{}: {}", at, fields[i].second, names[i]); };
    auto integer = [&](int i) {
      const std::vector<double> v = numbers(fields[i].first, where(i), 1);
      if (v[0] != std::floor(v[0]) || v[0] < 0 || v[0] > 2147483647.0) throw InputError(where(i) + ": must be an integer in [0, 2^31 - 1]");
      return static_cast<int>(v[0]);
    };
    BopResult r;
    r.sceneId = integer(0), r.imId = integer(1), r.objId = integer(2);
    r.score = numbers(fields[3].first, where(3), 1)[0];
    const std::vector<double> R = numbers(fields[4].first, where(4), 9), t = numbers(fields[5].first, where(5), 3);
    r.time = numbers(fields[6].first, where(6), 1)[0];
    Mat3d rot;
    rot << R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8];
    const Vec3d tv(t[0], t[1], t[2]);
    const std::string problem = rigidPoseProblem(rot, tv);
    if (!problem.empty()) throw InputError(where(4) + ": " + problem);
    r.camFromModel.linear() = rot;
    r.camFromModel.translation() = tv;
    r.text = line;
    out.push_back(r);
  }
  return out;
}

}  // namespace binsynth
