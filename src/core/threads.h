#pragma once
// The worker-thread count in force: the CLI's --threads limit (tbb::global_control), and inside
// a task arena (the Python API's per-generator budget) that arena's size, whichever is smaller.
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <string>

namespace binsynth {

inline int threadsInForce() {
  const int global = static_cast<int>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  return std::max(1, std::min(global, tbb::this_task_arena::max_concurrency()));
}

// "1 thread", "2 threads": for log lines.
inline std::string threadsText() {
  const int n = threadsInForce();
  return std::to_string(n) + (n == 1 ? " thread" : " threads");
}

}  // namespace binsynth
