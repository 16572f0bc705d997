#include "physics/coverage.h"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "physics/convex_polytope.h"

namespace binsynth {

Coverage measureCoverage(const std::vector<ConvexPiece>& pieces, const std::vector<Vec3d>& samples, double tolerance) {
  std::vector<ConvexPolytope> polys;
  for (const auto& p : pieces) polys.push_back(convexPolytope(p.points));
  // Per sample, its distance to the union: 0 inside a piece, else the nearest piece's distance.
  std::vector<double> dist(samples.size(), 0.0);
  tbb::parallel_for(size_t(0), samples.size(), [&](size_t i) {
    const Vec3d& x = samples[i];
    for (const ConvexPolytope& poly : polys) {
      const bool inBox = (x.array() >= poly.bounds.lo.array() - 1e-6).all() && (x.array() <= poly.bounds.hi.array() + 1e-6).all();
      if (inBox && poly.planeDistance(x) <= 1e-9) return;  // inside a piece: distance 0
    }
    // Outside every piece: the exact distance, nearest candidates first (a piece's box and
    // plane distances never exceed its true distance).
    std::vector<std::pair<double, size_t>> order;
    for (size_t k = 0; k < polys.size(); ++k) {
      const Vec3d out = (polys[k].bounds.lo - x).cwiseMax(x - polys[k].bounds.hi).cwiseMax(0.0);
      order.emplace_back(out.norm(), k);
    }
    std::sort(order.begin(), order.end());
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [lower, k] : order) {
      if (lower >= best) break;
      if (polys[k].planeDistance(x) >= best) continue;
      best = std::min(best, polys[k].distance(x));
    }
    dist[i] = best;
  });
  Coverage c;
  c.samples = samples.size();
  c.tolerance = tolerance;
  for (double d : dist) {
    c.worst = std::max(c.worst, d);
    if (d > tolerance) ++c.outside;
  }
  return c;
}

}  // namespace binsynth
