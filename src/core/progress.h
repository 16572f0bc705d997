#pragma once
// Job progress: on a terminal a bar redrawn in place (after an image or scene, at most 10 times a second) (done/total, ETA, scenes,
// images per minute, as many as fit the terminal's width); otherwise (logs, Slurm) one plain line
// per finished scene, and one per 10 images in scenes of 20 views or more.
#include <chrono>
#include <cstdio>
#include <string>

namespace binsynth {

class Progress {
 public:
  // item/group: what is counted ("img"/"scenes" for datasets, "pairs"/"chunks" for AAE sets).
  Progress(int scenes, int viewsPerScene, bool terminal, std::string item = "img", std::string group = "scenes");
  ~Progress();
  void imageDone();
  void sceneDone(int sceneIndex, int parts);
  // A scene counted in the total that this run will not make (another process made or is making it).
  void sceneSkipped();

 private:
  void drawBar();
  double elapsed() const;
  double eta() const;
  int scenes_, views_, scenesDone_ = 0, imagesDone_ = 0, sceneImages_ = 0;
  bool terminal_;
  std::string item_, group_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, lastDraw_;
};

// True when stderr is an interactive terminal.
bool stderrIsTerminal();
// Its width in columns (COLUMNS, else 80, when it has none).
int terminalColumns();
// The bar's text for a terminal `columns` wide: shorter than that, from 20 columns up.
std::string progressLine(int columns, int imagesDone, int images, int scenesDone, int scenes, double perMin, const std::string& eta,
                         const std::string& item = "img", const std::string& group = "scenes");

}  // namespace binsynth
