#pragma once
// The BOP challenge's results CSV (one pose estimate per line):
//   scene_id,im_id,obj_id,score,R,t,time
// R: 9 numbers row-major, t: 3 numbers (mm), space-separated; camera from model.
#include <filesystem>
#include <string>
#include <vector>

#include "core/math.h"

namespace binsynth {

struct BopResult {
  int sceneId = 0, imId = 0, objId = 0;
  double score = 0, time = -1;
  Rigid3d camFromModel = Rigid3d::Identity();
  std::string text;  // the line as read (without the newline)
};

// InputError "file:line:col: field: what" for a malformed line or a pose that is no rotation.
// A header line (starting with "scene_id") is skipped.
std::vector<BopResult> readBopResults(const std::filesystem::path& file);

}  // namespace binsynth
