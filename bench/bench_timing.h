#pragma once
// Timing for the benchmark programs: the median of repeated runs (machines are noisy).
#include <algorithm>
#include <chrono>
#include <functional>
#include <vector>

namespace binsynth {

inline double medianSeconds(int repeat, const std::function<void()>& f) {
  std::vector<double> t;
  for (int i = 0; i < repeat; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t.size() % 2 ? t[t.size() / 2] : 0.5 * (t[t.size() / 2 - 1] + t[t.size() / 2]);
}

}  // namespace binsynth
