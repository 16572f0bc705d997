#include "jobs/progress.h"

#include "core/memory_usage.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <string>

namespace binsynth {

bool stderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

namespace {
std::string clock(double s) {
  const long t = static_cast<long>(s + 0.5);
  return fmt::format("{:d}:{:02d}:{:02d}", t / 3600, (t / 60) % 60, t % 60);
}
}  // namespace

Progress::Progress(int scenes, int viewsPerScene, bool terminal)
    : scenes_(scenes), views_(viewsPerScene), terminal_(terminal), start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
  if (drawn_) std::fputc('\n', stderr);
}

double Progress::elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

double Progress::eta() const {
  const int total = scenes_ * views_;
  return imagesDone_ > 0 ? elapsed() / imagesDone_ * (total - imagesDone_) : 0.0;
}

void Progress::drawBar() {
  const int total = std::max(1, scenes_ * views_);
  constexpr int kWidth = 30;
  const int filled = kWidth * imagesDone_ / total;
  const double perMin = imagesDone_ / std::max(1e-9, elapsed()) * 60;
  std::fprintf(stderr, "\r[%s%s] %d/%d images, %d/%d scenes, %.1f img/min, ETA %s  ", std::string(filled, '#').c_str(),
               std::string(kWidth - filled, '.').c_str(), imagesDone_, scenes_ * views_, scenesDone_, scenes_, perMin, clock(eta()).c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::imageDone() {
  ++imagesDone_;
  if (terminal_) drawBar();
}

void Progress::sceneDone(int sceneIndex, int parts) {
  ++scenesDone_;
  if (terminal_) {
    drawBar();
    return;
  }
  const MemoryUsage mem = currentMemoryUsage();
  spdlog::info("scene {} done ({}/{} of this run, {} parts, {} views): {} elapsed, ETA {}, memory {:.0f} MiB (peak {:.0f} MiB)", sceneIndex,
               scenesDone_, scenes_, parts, views_, clock(elapsed()), clock(eta()), mem.residentMiB, mem.peakMiB);
}

}  // namespace binsynth
