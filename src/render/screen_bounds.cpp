#include "render/screen_bounds.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace binsynth {

namespace {

enum class Footprint { AllBehind, Unbounded, Bounded };

Polygon2 convexHull(Polygon2 pts);

// The image points whose convex hull holds the box's silhouette: the 8 projected corners or,
// with a lens distortion, the distorted outline of their pinhole hull sampled densely (the
// distortion bends its straight edges). Unbounded when a corner is behind the camera or the
// outline leaves the distortion's one-to-one region.
Footprint footprint(const Aabb3d& box, const Rigid3d& camFromModel, const PinholeIntrinsics& k, Polygon2& pts) {
  pts.clear();
  bool behind = false, allBehind = true;
  for (int c = 0; c < 8; ++c) {
    const Vec3d p = camFromModel * box.corner(c);
    if (p.z() <= 1e-6) {
      behind = true;
      continue;
    }
    allBehind = false;
    pts.push_back(k.distortion.any() ? Vec2d(p.x() / p.z(), p.y() / p.z()) : k.project(p));
  }
  if (allBehind) return Footprint::AllBehind;
  if (behind) return Footprint::Unbounded;
  if (!k.distortion.any()) return Footprint::Bounded;
  const Polygon2 hull = convexHull(pts);  // normalised pinhole coordinates
  constexpr int kSamples = 32;            // per edge: the chord of a bent edge stays far below a pixel
  pts.clear();
  for (size_t i = 0; i < hull.size(); ++i)
    for (int s = 0; s < kSamples; ++s) {
      const Vec2d q = hull[i] + (hull[(i + 1) % hull.size()] - hull[i]) * (double(s) / kSamples);
      if (!k.distortion.undistortedInDomain(q)) return Footprint::Unbounded;
      const Vec2d d = k.distortion.distort(q);
      pts.emplace_back(k.fx * d.x() + k.cx, k.fy * d.y() + k.cy);
    }
  return Footprint::Bounded;
}

}  // namespace

bool projectedRect(const Aabb3d& box, const Rigid3d& camFromModel, const PinholeIntrinsics& k, int xmin, int ymin, int xmax, int ymax,
                   int& x0, int& y0, int& x1, int& y1) {
  Polygon2 pts;
  const Footprint f = footprint(box, camFromModel, k, pts);
  if (f == Footprint::AllBehind) return false;
  if (f == Footprint::Unbounded) {  // the projection is unbounded: use the whole clip area
    x0 = xmin, y0 = ymin, x1 = xmax, y1 = ymax;
    return true;
  }
  double umin = std::numeric_limits<double>::infinity(), umax = -umin, vmin = umin, vmax = -umin;
  for (const Vec2d& uv : pts) {
    umin = std::min(umin, uv.x());
    umax = std::max(umax, uv.x());
    vmin = std::min(vmin, uv.y());
    vmax = std::max(vmax, uv.y());
  }
  auto clampTo = [](double v, int lo, int hi) { return static_cast<int>(std::clamp(v, double(lo), double(hi))); };
  x0 = clampTo(std::floor(umin) - 1, xmin, xmax);
  x1 = clampTo(std::ceil(umax) + 1, xmin, xmax);
  y0 = clampTo(std::floor(vmin) - 1, ymin, ymax);
  y1 = clampTo(std::ceil(vmax) + 1, ymin, ymax);
  return x0 <= x1 && y0 <= y1 && !(umax < xmin - 1 || umin > xmax + 1 || vmax < ymin - 1 || vmin > ymax + 1);
}

Polygon2 projectedHull(const Aabb3d& box, const Rigid3d& camFromModel, const PinholeIntrinsics& k) {
  Polygon2 pts;
  if (footprint(box, camFromModel, k, pts) != Footprint::Bounded) return {};
  return convexHull(std::move(pts));
}

namespace {

// Andrew's monotone chain, counter-clockwise in image coordinates.
Polygon2 convexHull(Polygon2 pts) {
  std::sort(pts.begin(), pts.end(), [](const Vec2d& a, const Vec2d& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  auto cross = [](const Vec2d& o, const Vec2d& a, const Vec2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  Polygon2 h(2 * pts.size());
  size_t n = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (n >= 2 && cross(h[n - 2], h[n - 1], pts[i]) <= 0) --n;
    h[n++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = n + 1; i > 0; --i) {
    while (n >= t && cross(h[n - 2], h[n - 1], pts[i - 1]) <= 0) --n;
    h[n++] = pts[i - 1];
  }
  h.resize(n > 1 ? n - 1 : n);
  return h;
}

}  // namespace

bool bandSpan(const Polygon2& poly, double ya, double yb, double& xmin, double& xmax) {
  auto clip = [](const Polygon2& in, double y, bool keepAbove) {
    Polygon2 out;
    for (size_t i = 0; i < in.size(); ++i) {
      const Vec2d& a = in[i];
      const Vec2d& b = in[(i + 1) % in.size()];
      const bool ina = keepAbove ? a.y() >= y : a.y() <= y, inb = keepAbove ? b.y() >= y : b.y() <= y;
      if (ina) out.push_back(a);
      if (ina != inb) {
        const double t = (y - a.y()) / (b.y() - a.y());
        out.emplace_back(a.x() + t * (b.x() - a.x()), y);
      }
    }
    return out;
  };
  const Polygon2 band = clip(clip(poly, ya, true), yb, false);
  if (band.empty()) return false;
  xmin = std::numeric_limits<double>::infinity();
  xmax = -xmin;
  for (const Vec2d& p : band) xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x());
  return true;
}

}  // namespace binsynth
