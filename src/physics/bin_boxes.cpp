#include "physics/bin_boxes.h"

namespace binsynth {

std::vector<BoxPiece> binBoxes(const BinSpec& bin) {
  const Vec3d in = bin.innerSize;
  const double w = bin.wall;
  const double ox = in.x() + 2 * w, oy = in.y() + 2 * w;
  return {
      {{0, 0, -w / 2}, {ox / 2, oy / 2, w / 2}},
      {{-(in.x() + w) / 2, 0, in.z() / 2}, {w / 2, oy / 2, in.z() / 2}},
      {{(in.x() + w) / 2, 0, in.z() / 2}, {w / 2, oy / 2, in.z() / 2}},
      {{0, -(in.y() + w) / 2, in.z() / 2}, {in.x() / 2, w / 2, in.z() / 2}},
      {{0, (in.y() + w) / 2, in.z() / 2}, {in.x() / 2, w / 2, in.z() / 2}},
  };
}

}  // namespace binsynth
