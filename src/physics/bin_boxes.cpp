#include "physics/bin_boxes.h"

#include <cmath>

#include "assets/primitives.h"

namespace binsynth {

std::vector<BoxPiece> binBoxes(const BinSpec& bin) {
  const Vec3d in = bin.innerSize;
  const double w = bin.wall;
  const double ox = in.x() + 2 * w, oy = in.y() + 2 * w;
  if (bin.wallSlopeDeg > 0) {
    const double a = bin.wallSlopeDeg * 3.14159265358979323846 / 180, c = std::cos(a), s = std::sin(a), h = in.z();
    const double halfLength = 0.5 * h / c, inset = h * std::tan(a);
    std::vector<BoxPiece> boxes{{{0, 0, -w / 2}, {ox / 2, oy / 2, w / 2}, Mat3d::Identity()}};
    // A wall's inner face runs from the floor's edge (inset from the rim) up to the rim; the box
    // lies behind it, turned about y (walls at +-x) or x (walls at +-y) by the slope.
    for (const int side : {-1, 1}) {
      Mat3d r;
      r << c, 0, side * s, 0, 1, 0, -side * s, 0, c;  // box x: the wall's outward normal, box z: up along the wall
      const double mid = side * (in.x() / 2 - inset / 2);
      boxes.push_back({{mid + side * (w / 2) * c, 0, h / 2 - (w / 2) * s}, {w / 2, oy / 2, halfLength}, r});
    }
    for (const int side : {-1, 1}) {
      Mat3d r;
      r << 1, 0, 0, 0, c, side * s, 0, -side * s, c;  // box y: the wall's outward normal
      const double mid = side * (in.y() / 2 - inset / 2);
      boxes.push_back({{0, mid + side * (w / 2) * c, h / 2 - (w / 2) * s}, {in.x() / 2, w / 2, halfLength}, r});
    }
    return boxes;
  }
  return {
      {{0, 0, -w / 2}, {ox / 2, oy / 2, w / 2}},
      {{-(in.x() + w) / 2, 0, in.z() / 2}, {w / 2, oy / 2, in.z() / 2}},
      {{(in.x() + w) / 2, 0, in.z() / 2}, {w / 2, oy / 2, in.z() / 2}},
      {{0, -(in.y() + w) / 2, in.z() / 2}, {in.x() / 2, w / 2, in.z() / 2}},
      {{0, (in.y() + w) / 2, in.z() / 2}, {in.x() / 2, w / 2, in.z() / 2}},
  };
}

TriangleMesh binBoxesMesh(const BinSpec& bin) {
  TriangleMesh m;
  for (const BoxPiece& b : binBoxes(bin)) {
    TriangleMesh box = makeBox(2 * b.halfExtents, Vec3d::Zero());
    for (auto& p : box.positions) p = (b.rotation * p.cast<double>() + b.center).cast<float>();
    for (auto& n : box.normals) n = (b.rotation * n.cast<double>()).cast<float>();
    appendMesh(m, box);
  }
  return m;
}

}  // namespace binsynth
