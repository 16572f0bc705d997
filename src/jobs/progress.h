#pragma once
// Job progress: on a terminal a bar redrawn in place after every image (done/total, images per
// minute, ETA); otherwise (logs, Slurm) one plain line per finished scene.
#include <chrono>
#include <cstdio>

namespace binsynth {

class Progress {
 public:
  Progress(int scenes, int viewsPerScene, bool terminal);
  ~Progress();
  void imageDone();
  void sceneDone(int sceneIndex, int parts);

 private:
  void drawBar();
  double elapsed() const;
  double eta() const;
  int scenes_, views_, scenesDone_ = 0, imagesDone_ = 0;
  bool terminal_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
};

// True when stderr is an interactive terminal.
bool stderrIsTerminal();

}  // namespace binsynth
