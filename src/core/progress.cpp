#include "core/progress.h"

#include "core/memory_usage.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdlib>

#include <algorithm>
#include <string>
#include <vector>

namespace binsynth {

bool stderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

int terminalColumns() {
  winsize w{};
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col > 0) return w.ws_col;
  if (const char* c = std::getenv("COLUMNS"); c && std::atoi(c) > 0) return std::atoi(c);
  return 80;
}

namespace {
std::string clock(double s) {
  const long t = static_cast<long>(s + 0.5);
  return fmt::format("{:d}:{:02d}:{:02d}", t / 3600, (t / 60) % 60, t % 60);
}
}  // namespace

Progress::Progress(int scenes, int viewsPerScene, bool terminal, std::string item, std::string group)
    : scenes_(scenes), views_(viewsPerScene), terminal_(terminal), item_(std::move(item)), group_(std::move(group)), start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
  if (drawn_) std::fputc('\n', stderr);
}

double Progress::elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

double Progress::eta() const {
  const int total = scenes_ * views_;
  return imagesDone_ > 0 ? elapsed() / imagesDone_ * (total - imagesDone_) : 0.0;
}

// The bar's line never reaches the last column (a full line wraps on some terminals): the
// counters first, dropped from the least useful on narrow terminals, the bar takes what is left.
std::string progressLine(int columns, int imagesDone, int images, int scenesDone, int scenes, double perMin, const std::string& eta,
                         const std::string& item, const std::string& group) {
  const int room = std::max(20, columns) - 1;
  const std::vector<std::string> parts = {fmt::format(" {}/{} {}", imagesDone, images, item), fmt::format(" ETA {}", eta),
                                          fmt::format(" {}/{} {}", scenesDone, scenes, group), fmt::format(" {:.1f}/min", perMin)};
  std::string text = parts[0];  // the image count always; then what fits beside a bar of 10
  for (size_t i = 1; i < parts.size(); ++i)
    if (static_cast<int>(text.size() + parts[i].size()) + 12 <= room) text += parts[i];
  const int width = std::clamp(room - static_cast<int>(text.size()) - 2, 1, 40);
  const int filled = images > 0 ? width * imagesDone / images : 0;
  return "[" + std::string(filled, '#') + std::string(width - filled, '.') + "]" + text;
}

void Progress::drawBar() {
  const double perMin = imagesDone_ / std::max(1e-9, elapsed()) * 60;
  const std::string line = progressLine(terminalColumns(), imagesDone_, scenes_ * views_, scenesDone_, scenes_, perMin, clock(eta()), item_, group_);
  std::fprintf(stderr, "\r%s\x1b[K", line.c_str());  // erase what a longer earlier line left
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::imageDone() {
  ++imagesDone_;
  ++sceneImages_;
  if (terminal_) {
    // At most 10 redraws a second (AAE pairs come by the hundred per second).
    const auto now = std::chrono::steady_clock::now();
    if (now - lastDraw_ >= std::chrono::milliseconds(100) || imagesDone_ == scenes_ * views_) {
      lastDraw_ = now;
      drawBar();
    }
    return;
  }
  // Long scenes get a line every 10 images (chunks of pairs: every quarter), so a log never goes
  // quiet for a whole scene.
  const int every = group_ == "scenes" ? 10 : std::max(10, views_ / 4);
  if (views_ >= 20 && sceneImages_ % every == 0 && sceneImages_ < views_)
    spdlog::info("{} {} of this run: {}/{} {}, {} elapsed, ETA {}", group_ == "scenes" ? "scene" : "chunk", scenesDone_ + 1, sceneImages_, views_,
                 group_ == "scenes" ? "views" : item_, clock(elapsed()), clock(eta()));
}

void Progress::sceneSkipped() { scenes_ = std::max(scenesDone_, scenes_ - 1); }

void Progress::sceneDone(int sceneIndex, int parts) {
  ++scenesDone_;
  sceneImages_ = 0;
  if (terminal_) {
    drawBar();
    return;
  }
  const MemoryUsage mem = currentMemoryUsage();
  if (group_ != "scenes") {
    spdlog::info("chunk {} done ({}/{} of this run, {} {}): {} elapsed, ETA {}, memory {:.0f} MiB (peak {:.0f} MiB)", sceneIndex, scenesDone_,
                 scenes_, parts, item_, clock(elapsed()), clock(eta()), mem.residentMiB, mem.peakMiB);
    return;
  }
  spdlog::info("scene {} done ({}/{} of this run, {} parts, {} views): {} elapsed, ETA {}, memory {:.0f} MiB (peak {:.0f} MiB)", sceneIndex,
               scenesDone_, scenes_, parts, views_, clock(elapsed()), clock(eta()), mem.residentMiB, mem.peakMiB);
}

}  // namespace binsynth
