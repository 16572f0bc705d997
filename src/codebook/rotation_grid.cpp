#include "codebook/rotation_grid.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "core/rng.h"

namespace binsynth {

namespace {
constexpr double kPi = 3.14159265358979323846;

struct QuantKey {
  long x, y, z;
  bool operator<(const QuantKey& o) const { return std::tie(x, y, z) < std::tie(o.x, o.y, o.z); }
};
QuantKey quantize(const Vec3d& p) { return {std::lround(p.x() * 1e9), std::lround(p.y() * 1e9), std::lround(p.z() * 1e9)}; }

double azimuth(const Vec3d& p) {
  const double a = std::atan2(p.y(), p.x());
  return a < 0 ? a + 2 * kPi : a;
}
}  // namespace

std::vector<Vec3d> icosphereViews(int f) {
  const double c = (1.0 + std::sqrt(5.0)) / 2.0;
  // The reference's icosahedron (vertex and face order of view_sampler.hinter_sampling).
  const Vec3d ico[12] = {{-1, c, 0}, {1, c, 0}, {-1, -c, 0}, {1, -c, 0}, {0, -1, c}, {0, 1, c},
                         {0, -1, -c}, {0, 1, -c}, {c, 0, -1}, {c, 0, 1}, {-c, 0, -1}, {-c, 0, 1}};
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                            {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                            {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  // Flat subdivision of each face into f^2 triangles, points merged across faces.
  std::vector<Vec3d> pts;
  std::map<QuantKey, int> index;
  std::vector<std::set<int>> conns;
  auto pointId = [&](const Vec3d& p) {
    auto [it, inserted] = index.emplace(quantize(p), static_cast<int>(pts.size()));
    if (inserted) {
      pts.push_back(p);
      conns.emplace_back();
    }
    return it->second;
  };
  for (const auto& face : faces) {
    const Vec3d A = ico[face[0]], B = ico[face[1]], C = ico[face[2]];
    std::vector<std::vector<int>> grid(f + 1);
    for (int i = 0; i <= f; ++i)
      for (int j = 0; j <= f - i; ++j) grid[i].push_back(pointId((double(f - i - j) * A + double(i) * B + double(j) * C) / double(f)));
    auto link = [&](int a, int b) {
      conns[a].insert(b);
      conns[b].insert(a);
    };
    for (int i = 0; i <= f; ++i)
      for (int j = 0; j <= f - i; ++j) {
        if (j + 1 <= f - i) link(grid[i][j], grid[i][j + 1]);
        if (i + 1 <= f && j <= f - i - 1) link(grid[i][j], grid[i + 1][j]);
        if (i + 1 <= f && j >= 1) link(grid[i][j], grid[i + 1][j - 1]);
      }
  }
  for (auto& p : pts) p.normalize();
  // Reference order: the top point, then rings of not yet visited neighbours, each ring sorted
  // by azimuth (ties by point id; the reference's tie order is CPython's set order).
  int top = 0;
  for (int i = 1; i < static_cast<int>(pts.size()); ++i)
    if (pts[i].z() > pts[top].z()) top = i;
  std::vector<int> order;
  std::vector<bool> done(pts.size(), false);
  std::vector<int> todo = {top};
  while (order.size() != pts.size()) {
    std::stable_sort(todo.begin(), todo.end(), [&](int a, int b) { return azimuth(pts[a]) < azimuth(pts[b]); });
    std::set<int> next;
    for (int id : todo) {
      order.push_back(id);
      done[id] = true;
      next.insert(conns[id].begin(), conns[id].end());
    }
    todo.clear();
    for (int id : next)
      if (!done[id]) todo.push_back(id);
  }
  std::vector<Vec3d> out;
  for (int id : order) out.push_back(pts[id]);
  return out;
}

Mat3d lookAtRotation(const Vec3d& p) {
  const Vec3d f = (-p).normalized();
  Vec3d s = f.cross(Vec3d::UnitZ());
  if (s.x() == 0 && s.y() == 0 && s.z() == 0) s = Vec3d::UnitX();  // looking along +-z
  s.normalize();
  const Vec3d u = s.cross(f);
  Mat3d r;
  r.row(0) = s;   // OpenGL rows s, u, -f, then y and z flipped for OpenCV: s, -u, f
  r.row(1) = -u;
  r.row(2) = f;
  return r;
}

static Mat3d rotZ(double a) {
  Mat3d r;
  r << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return r;
}

RotationGrid icosphereGrid(int f, int inPlane, bool endpointQuirk) {
  RotationGrid g;
  g.type = "icosphere";
  g.frequency = f;
  g.inPlane = inPlane > 0 ? inPlane : std::max(1, static_cast<int>(std::lround(360.0 * f / 63.43)));
  g.endpointQuirk = endpointQuirk;
  const auto views = icosphereViews(f);
  const int C = g.inPlane;
  for (size_t v = 0; v < views.size(); ++v) {
    const Mat3d rv = lookAtRotation(views[v]);
    for (int k = 0; k < C; ++k) {
      const double gamma = endpointQuirk ? (C > 1 ? 2 * kPi * k / (C - 1) : 0.0) : 2 * kPi * k / C;
      g.rotations.push_back(rotZ(-gamma) * rv);
      g.viewIndex.push_back(static_cast<int>(v));
      g.inPlaneIndex.push_back(k);
    }
  }
  g.predictedCoveringDeg = 207.0 / std::cbrt(double(g.rotations.size()));
  return g;
}

RotationGrid aaeGrid(bool endpointQuirk) {
  RotationGrid g = icosphereGrid(16, 36, endpointQuirk);
  g.type = "aae";
  g.predictedCoveringDeg = endpointQuirk ? 5.81 : 5.68;  // measured over the whole grid (docs/codebook.md)
  return g;
}

RotationGrid healpixGrid(int n) {
  RotationGrid g;
  g.type = "healpix";
  g.nside = n;
  const int M = 6 * n;
  g.inPlane = M;
  int view = 0;
  for (int i = 1; i <= 4 * n - 1; ++i) {
    double z;
    int count;
    double phiOffset, phiStep;
    if (i < n) {
      z = 1 - double(i) * i / (3.0 * n * n);
      count = 4 * i;
      phiStep = kPi / (2 * i);
      phiOffset = 0.5;
    } else if (i <= 3 * n) {
      z = 4.0 / 3.0 - 2.0 * i / (3.0 * n);
      count = 4 * n;
      phiStep = kPi / (2 * n);
      phiOffset = 0.5 * ((i - n + 1) % 2);
    } else {
      const int m = 4 * n - i;
      z = -(1 - double(m) * m / (3.0 * n * n));
      count = 4 * m;
      phiStep = kPi / (2 * m);
      phiOffset = 0.5;
    }
    const double theta = std::acos(std::clamp(z, -1.0, 1.0));
    for (int j = 1; j <= count; ++j, ++view) {
      const double phi = phiStep * (j - phiOffset);
      for (int k = 0; k < M; ++k) {
        const double psi = (k + 0.5) * 2 * kPi / M;
        const Eigen::Quaterniond q(std::cos(theta / 2) * std::cos(psi / 2), std::cos(theta / 2) * std::sin(psi / 2),
                                   std::sin(theta / 2) * std::cos(phi + psi / 2), std::sin(theta / 2) * std::sin(phi + psi / 2));
        g.rotations.push_back(q.normalized().toRotationMatrix());
        g.viewIndex.push_back(view);
        g.inPlaneIndex.push_back(k);
      }
    }
  }
  g.predictedCoveringDeg = 231.0 / std::cbrt(double(g.rotations.size()));
  return g;
}

RotationGrid gridForSpacing(const std::string& type, double spacingDeg, long count) {
  if (type == "aae") return aaeGrid(false);
  if (type == "healpix") {
    for (int n = 1;; ++n) {
      const double N = 72.0 * n * n * n;
      if ((count > 0 && N >= count) || (count <= 0 && 231.0 / std::cbrt(N) <= spacingDeg)) return healpixGrid(n);
    }
  }
  for (int f = 1;; ++f) {
    const int C = std::max(1, static_cast<int>(std::lround(360.0 * f / 63.43)));
    const double N = (10.0 * f * f + 2) * C;
    if ((count > 0 && N >= count) || (count <= 0 && 207.0 / std::cbrt(N) <= spacingDeg)) return icosphereGrid(f);
  }
}

double rotationDistanceDeg(const Mat3d& a, const Mat3d& b) { return rotationAngleDeg(a, b); }

double measureCoveringRadiusDeg(const std::vector<Mat3d>& rotations, int probes, uint64_t seed, const std::vector<Mat3d>& symmetries) {
  // Quaternions (sign-free distance |<q1, q2>|), in float for a fast brute-force search.
  std::vector<Eigen::Vector4f> q;
  q.reserve(rotations.size() * std::max<size_t>(1, symmetries.size() + 1));
  auto addQ = [&](const Mat3d& r) {
    const Eigen::Quaterniond qq(r);
    q.emplace_back(float(qq.w()), float(qq.x()), float(qq.y()), float(qq.z()));
  };
  for (const auto& r : rotations) {
    addQ(r);
    for (const auto& s : symmetries) addQ(r * s);  // R S renders the same image as R
  }
  auto nearestDot = [&](const Eigen::Vector4f& p) {
    float best = 0;
    for (const auto& g : q) best = std::max(best, std::abs(g.dot(p)));
    return best;
  };
  auto randomQ = [](Rng& rng) {
    const double u1 = rng.uniform(), u2 = 2 * kPi * rng.uniform(), u3 = 2 * kPi * rng.uniform();
    return Eigen::Vector4f(float(std::sqrt(1 - u1) * std::sin(u2)), float(std::sqrt(1 - u1) * std::cos(u2)), float(std::sqrt(u1) * std::sin(u3)),
                           float(std::sqrt(u1) * std::cos(u3)));
  };
  std::vector<Eigen::Vector4f> probe(probes);
  std::vector<float> dots(probes);
  Rng rng(deriveSeed(seed, 0, "covering-probes"));
  for (auto& p : probe) p = randomQ(rng);
  tbb::parallel_for(0, probes, [&](int i) { dots[i] = nearestDot(probe[i]); });
  // Local ascent from the 16 worst probes: random steps that increase the distance.
  std::vector<int> idx(probes);
  for (int i = 0; i < probes; ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](int a, int b) { return dots[a] < dots[b] || (dots[a] == dots[b] && a < b); });
  const int worst = std::min(16, probes);
  std::vector<float> refined(worst);
  tbb::parallel_for(0, worst, [&](int w) {
    Rng local(deriveSeed(seed, static_cast<uint64_t>(w), "covering-ascent"));
    Eigen::Vector4f p = probe[idx[w]];
    float d = dots[idx[w]];
    for (double step = 0.02; step > 1e-4; step *= 0.7)
      for (int it = 0; it < 12; ++it) {
        Eigen::Vector4f c = p + float(step) * randomQ(local);
        c.normalize();
        const float dc = nearestDot(c);
        if (dc < d) {
          d = dc;
          p = c;
        }
      }
    refined[w] = d;
  });
  float minDot = 1;
  for (float d : dots) minDot = std::min(minDot, d);
  for (float d : refined) minDot = std::min(minDot, d);
  return 2.0 * std::acos(std::clamp(double(minDot), -1.0, 1.0)) * 180.0 / kPi;
}

Mat3d haarRandomRotation(Rng& rng) {
  const double u1 = rng.uniform(), u2 = 2 * kPi * rng.uniform(), u3 = 2 * kPi * rng.uniform();
  const Eigen::Quaterniond q(std::sqrt(u1) * std::cos(u3), std::sqrt(1 - u1) * std::sin(u2), std::sqrt(1 - u1) * std::cos(u2),
                             std::sqrt(u1) * std::sin(u3));
  return q.toRotationMatrix();
}

}  // namespace binsynth
