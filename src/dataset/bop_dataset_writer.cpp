#include "dataset/bop_dataset_writer.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>

#include "core/atomic_file.h"
#include "core/error.h"

namespace binsynth {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json readJsonOr(const fs::path& file, json fallback) {
  std::ifstream in(file);
  if (!in) return fallback;
  try {
    return json::parse(in);
  } catch (const std::exception& e) {
    throw InputError(file.string() + ": not valid JSON (" + e.what() + "): not a binsynth dataset, or damaged");
  }
}

void flatten(const json& j, const std::string& prefix, std::map<std::string, std::string>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i) flatten(j[i], prefix + "[" + std::to_string(i) + "]", out);
  } else {
    out[prefix] = j.is_string() ? j.get<std::string>() : j.dump();
  }
}

// Rewrites `file` only when it does not already hold exactly `text`.
void writeIfChanged(const fs::path& file, const std::string& text) {
  std::error_code ec;
  if (!fs::exists(file, ec) || !fileAbsentOrHolds(file, text)) writeTextFileAtomically(file, text);
}

int jobFirst(const json& job) { return job.value("first_scene", 0); }

// What changed between two records of a job: config keys, mesh contents, the binsynth version.
std::string jobChanges(const json& before, const json& after) {
  std::string s = jsonDifferences(before.value("config", json()), after.value("config", json()));
  auto add = [&](const std::string& what) { s += (s.empty() ? "" : ", ") + what; };
  const json mb = before.value("meshes", json::object()), ma = after.value("meshes", json::object());
  for (auto it = ma.begin(); it != ma.end(); ++it)
    if (mb.contains(it.key()) && mb[it.key()] != it.value()) add("the content of " + it.key());
  if (before.value("generator", "") != after.value("generator", ""))
    add(before.value("generator", std::string("?")) + " -> " + after.value("generator", std::string("?")));
  return s.empty() ? "settings derived from it" : s;
}
int jobEnd(const json& job) { return jobFirst(job) + job.value("scenes", 0); }

}  // namespace

std::string jsonDifferences(const json& before, const json& after) {
  std::map<std::string, std::string> a, b;
  flatten(before, "", a);
  flatten(after, "", b);
  std::vector<std::string> diffs;
  for (const auto& [k, v] : a)
    if (!b.count(k)) diffs.push_back(k + " " + v + " -> (none)");
    else if (b[k] != v) diffs.push_back(k + " " + v + " -> " + b[k]);
  for (const auto& [k, v] : b)
    if (!a.count(k)) diffs.push_back(k + " (none) -> " + v);
  std::string s;
  for (size_t i = 0; i < std::min<size_t>(diffs.size(), 6); ++i) s += (i ? ", " : "") + diffs[i];
  if (diffs.size() > 6) s += fmt::format(" and {} more", diffs.size() - 6);
  return s;
}

std::vector<std::pair<int, int>> datasetScenesAndViews(const json& record) {
  std::vector<std::pair<int, int>> out;
  if (record.contains("jobs") && record["jobs"].is_array()) {
    for (const json& j : record["jobs"])
      for (int k = jobFirst(j); k < jobEnd(j); ++k) out.push_back({k, j.value("views", 0)});
  } else if (record.contains("scenes") && record["scenes"].is_number_integer()) {
    for (int k = 0; k < record["scenes"].get<int>(); ++k) out.push_back({k, record.value("views", 0)});
  }
  std::sort(out.begin(), out.end());
  return out;
}

BopDatasetWriter::BopDatasetWriter(fs::path root, const DatasetJobContent& c, bool overwrite)
    : root_(std::move(root)), split_(root_ / c.datasetFields.value("split", std::string("train_pbr"))), layouts_(datasetLayouts(c.datasetFields)) {
  ensureDirectory(root_);
  const FileLock held = FileLock::lock(root_ / ".binsynth.lock");
  const fs::path recordFile = root_ / "binsynth_dataset.json", infoFile = root_ / "models" / "models_info.json";
  json record = readJsonOr(recordFile, json());
  const bool fresh = record.is_null();
  const std::string where = recordFile.string();
  // The job's record: new, the same (resume), changed (refused, or replaced with overwrite).
  json jobs = fresh ? json::array() : record.value("jobs", json::array());
  std::vector<int> replaced;
  if (!fresh && !record.contains("jobs")) {
    if (!overwrite) throw InputError(where + ": written by an older binsynth (no job records); use a new --out, or --overwrite to replace it");
    for (int k = 0; k < record.value("scenes", 0); ++k) replaced.push_back(k);  // the old dataset goes whole
    record = json::object();
  }
  const int first = jobFirst(c.job), end = jobEnd(c.job);
  json kept = json::array();
  for (const json& j : jobs) {
    if (jobFirst(j) == first && j == c.job) continue;  // resuming: added back below
    if (jobFirst(j) == first) {
      if (!overwrite)
        throw InputError(fmt::format("{}: scenes {}-{} were made with another config ({}); use a new --out, or --overwrite to replace them", where,
                                     jobFirst(j), jobEnd(j) - 1, jobChanges(j, c.job)));
      for (int k = jobFirst(j); k < jobEnd(j); ++k) replaced.push_back(k);
      continue;
    }
    if (jobFirst(j) < end && first < jobEnd(j))
      throw InputError(fmt::format("{}: scenes {}-{} overlap another job's scenes {}-{}; give this job another first_scene", where, first, end - 1,
                                   jobFirst(j), jobEnd(j) - 1));
    kept.push_back(j);
  }
  const bool alone = kept.empty();  // no other job shares the folder: overwrite may replace the root files too
  if (!fresh && !record.empty()) {
    for (auto it = c.datasetFields.begin(); it != c.datasetFields.end(); ++it)
      if (record.value(it.key(), json()) != it.value() && !(overwrite && alone))
        throw InputError(fmt::format("{}: {} is {} for the jobs already there, {} for this one; use a new --out{}", where, it.key(),
                                     record.value(it.key(), json()).dump(), it.value().dump(), alone ? ", or --overwrite" : ""));
  }
  for (const auto& [name, text] : c.cameraFiles)
    if (!fileAbsentOrHolds(root_ / name, text) && !(overwrite && alone))
      throw InputError((root_ / name).string() + " already holds another camera; use a new --out" + (alone ? ", or --overwrite" : ""));
  json info = overwrite && alone ? json::object() : readJsonOr(infoFile, json::object());
  for (const DatasetModelFile& m : c.models) {
    const fs::path ply = root_ / "models" / fmt::format("obj_{:06d}.ply", m.objId);
    const std::string key = std::to_string(m.objId);
    const bool textureDiffers = !m.textureName.empty() && !fileAbsentOrHolds(root_ / "models" / m.textureName, m.textureBytes);
    if (!(overwrite && alone) && (!fileAbsentOrHolds(ply, m.ply) || textureDiffers || (info.contains(key) && info[key] != m.info)))
      throw InputError(fmt::format("{}: obj_id {} is already another part (mesh or models_info entry differ); give this part another obj_id{}",
                                   ply.string(), m.objId, alone ? ", or --overwrite" : ""));
    info[key] = m.info;
  }
  // Checked: now write.
  if (overwrite && alone) {
    std::error_code ec;
    // Every camera*.json and coco_annotations*.json: a rig's or a single camera's, whichever was there.
    for (const auto& e : fs::directory_iterator(root_, ec)) {
      const std::string n = e.path().filename().string();
      if (e.path().extension() == ".json" && (n.rfind("camera", 0) == 0 || n.rfind("coco_annotations", 0) == 0)) fs::remove(e.path(), ec);
    }
    fs::remove_all(root_ / "models", ec);
  }
  for (const int k : replaced) {
    std::error_code ec;
    fs::remove_all(sceneDir(k), ec);
  }
  if (!replaced.empty()) {
    std::error_code ec;
    for (const BopLayout& l : layouts_) fs::remove(root_ / l.datasetCoco(), ec);
  }
  ensureDirectory(root_ / "models");
  ensureDirectory(split_);
  removeStalePartials(root_, false);
  removeStalePartials(root_ / "models", false);
  for (const auto& [name, text] : c.cameraFiles) writeFileOnce(root_ / name, text);
  for (const DatasetModelFile& m : c.models) {
    if (!m.textureName.empty()) writeFileOnce(root_ / "models" / m.textureName, m.textureBytes);  // before the PLY that names it
    writeFileOnce(root_ / "models" / fmt::format("obj_{:06d}.ply", m.objId), m.ply);
  }
  const std::string infoText = info.dump(2) + "\n";
  writeIfChanged(infoFile, infoText);
  kept.push_back(c.job);
  std::sort(kept.begin(), kept.end(), [](const json& a, const json& b) { return jobFirst(a) < jobFirst(b); });
  json next = c.datasetFields;
  int total = 0;
  for (const json& j : kept) total += j.value("scenes", 0);
  next["scenes"] = total;
  next["jobs"] = kept;
  const std::string text = next.dump(2) + "\n";
  writeIfChanged(recordFile, text);
}

fs::path BopDatasetWriter::sceneDir(int scene) const { return split_ / fmt::format("{:06d}", scene); }

std::optional<FileLock> BopDatasetWriter::claimScene(int scene) const { return FileLock::tryLock(split_ / fmt::format(".{:06d}.lock", scene)); }

FinalizeResult BopDatasetWriter::finalize() const { return finalizeDatasetAt(root_); }

FinalizeResult finalizeDatasetAt(const fs::path& root) {
  const json record = readJsonOr(root / "binsynth_dataset.json", json());
  if (record.is_null()) throw InputError((root / "binsynth_dataset.json").string() + ": missing (not a folder written by binsynth generate)");
  std::vector<int> ids;
  for (const auto& [k, views] : datasetScenesAndViews(record)) ids.push_back(k);
  if (ids.empty()) throw InputError((root / "binsynth_dataset.json").string() + ": no scenes recorded");
  return finalizeDataset(root, record.value("split", std::string("train_pbr")), ids, record.value("name", std::string("binsynth")),
                         datasetLayouts(record));
}

}  // namespace binsynth
