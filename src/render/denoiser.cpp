#include "render/denoiser.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/fast_exp.h"

namespace binsynth {

namespace {

constexpr float kMinAlbedo = 0.01f;  // demodulation floor: black parts keep a finite irradiance
constexpr int32_t kNoLayer = -2147483647 - 1;

struct Planes {
  int w = 0, h = 0;
  std::vector<float> r, g, b, var;  // demodulated colour and its luminance variance
};

float lum(float r, float g, float b) { return 0.2126f * r + 0.7152f * g + 0.0722f * b; }

// The guides, one plane each (the filter runs along rows, several pixels at once).
struct Guides {
  int w = 0, h = 0;
  std::vector<float> nx, ny, nz, z, ar, ag, ab, dzdx, dzdy;
  std::vector<int32_t> id;
};

Guides makeGuides(const PixelFeatures& f, const std::vector<int32_t>& instance) {
  Guides g;
  const int w = g.w = f.depth.width, h = g.h = f.depth.height;
  const size_t n = size_t(w) * h;
  for (auto* v : {&g.nx, &g.ny, &g.nz, &g.z, &g.ar, &g.ag, &g.ab, &g.dzdx, &g.dzdy}) v->resize(n);
  g.id.assign(n, 0);
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const size_t p = size_t(y) * w + x;
      float nx = f.normal.at(x, y, 0), ny = f.normal.at(x, y, 1), nz = f.normal.at(x, y, 2);
      const float len = std::sqrt(nx * nx + ny * ny + nz * nz);
      if (len > 0) nx /= len, ny /= len, nz /= len;
      g.nx[p] = nx, g.ny[p] = ny, g.nz[p] = nz;
      g.z[p] = f.depth.at(x, y);
      g.ar[p] = f.albedo.at(x, y, 0), g.ag[p] = f.albedo.at(x, y, 1), g.ab[p] = f.albedo.at(x, y, 2);
      if (!instance.empty()) g.id[p] = instance[p];
    }
  });
  // Depth gradient per pixel (the smaller one-sided difference within the same instance), so
  // that a tilted plane's depth change along the filter footprint is not taken for an edge.
  auto slope = [&](int x, int y, int dx, int dy) {
    const size_t c = size_t(y) * w + x;
    float best = 1e30f;
    for (int s : {-1, 1}) {
      const int xx = x + s * dx, yy = y + s * dy;
      if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
      const size_t q = size_t(yy) * w + xx;
      if (g.id[q] == g.id[c]) best = std::min(best, std::abs(g.z[q] - g.z[c]));
    }
    return best < 1e29f ? best : 0.0f;
  };
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const size_t p = size_t(y) * w + x;
      g.dzdx[p] = slope(x, y, 1, 0), g.dzdy[p] = slope(x, y, 0, 1);
    }
  });
  return g;
}

constexpr float kB3[5] = {1.0f / 16, 1.0f / 4, 3.0f / 8, 1.0f / 4, 1.0f / 16};  // the a-trous kernel

// nw exp(-e); 0 beyond e = 40 (below 5e-18 of nw).
// (Written without branches, here and in the row loops, so that the compiler vectorises them.)
inline float guidedWeight(float nw, float e) {
  const float x = nw * expNonPositive(-e);
  return e < 40.0f ? x : 0.0f;
}

// The weight the guides alone give q = p + step (i, j), as nw exp(-e): ids, normals, depth,
// albedo. Computed for the pixels x0 <= x < x1 of row y (q in row yy) at once, into nw[x] and
// e[x]; nw = 0 where the weight is 0 (another id, normals turned away). The filter adds the
// colour's exponent to e and takes one exp.
class GuideWeight {
 public:
  explicit GuideWeight(const DenoiseSettings& s)
      : invDepth_(1.0f / float(s.depthSigma)), invAlbedo2_(1.0f / float(s.albedoSigma * s.albedoSigma)),
        normalSquarings_(std::max(0, int(std::lround(std::log2(std::max(1.0, s.normalPower)))))) {}

  void row(const Guides& g, int y, int yy, int i, int j, int step, int x0, int x1, float* nw, float* e) const {
    const size_t p0 = size_t(y) * g.w, q0 = size_t(yy) * g.w + i * step;
    const float* nx = g.nx.data();
    const float* ny = g.ny.data();
    const float* nz = g.nz.data();
    const float* z = g.z.data();
    const int32_t* id = g.id.data();
    for (int x = x0; x < x1; ++x) {
      const size_t p = p0 + x, q = q0 + x;
      const float dot = std::max(0.0f, nx[p] * nx[q] + ny[p] * ny[q] + nz[p] * nz[q]);
      const bool pEscaped = z[p] <= 0, qEscaped = z[q] <= 0;
      // Escaped rays pool only with each other; another instance not at all (squared to 0 below).
      const float n = pEscaped || qEscaped ? (pEscaped && qEscaped ? 1.0f : 0.0f) : dot;
      nw[x] = id[p] == id[q] ? n : 0.0f;
    }
    for (int k = 0; k < normalSquarings_; ++k)
      for (int x = x0; x < x1; ++x) nw[x] *= nw[x];
    for (int x = x0; x < x1; ++x) nw[x] = nw[x] < 1e-6f ? 0.0f : nw[x];
    const float* ar = g.ar.data();
    const float* ag = g.ag.data();
    const float* ab = g.ab.data();
    const float* dzdx = g.dzdx.data();
    const float* dzdy = g.dzdy.data();
    const float ai = float(std::abs(i) * step), aj = float(std::abs(j) * step);
    const float invDepth = invDepth_, invAlbedo2 = invAlbedo2_;  // locals: the stores below cannot change them
    for (int x = x0; x < x1; ++x) {
      const size_t p = p0 + x, q = q0 + x;
      const float dzExpected = (dzdx[p] * ai + dzdy[p] * aj) + 1e-3f * z[p];
      const float da = (ar[p] - ar[q]) * (ar[p] - ar[q]) + (ag[p] - ag[q]) * (ag[p] - ag[q]) + (ab[p] - ab[q]) * (ab[p] - ab[q]);
      const float dz = std::abs(z[p] - z[q]);  // 0 between two escaped rays, whose dzExpected is 0 too
      // dzExpected is 0 only at an escaped p (whose weight is 0 but with other escaped rays,
      // where dz = 0 too): the floor keeps 0 / 0 out, and changes no other quotient.
      e[x] = dz * invDepth / std::max(dzExpected, 1e-30f) + da * invAlbedo2;
    }
  }

 private:
  float invDepth_, invAlbedo2_;
  int normalSquarings_;
};

// The taps of the 5x5 kernel at `step` px that fall inside the image, for row y: calls
// tap(i, j, yy, x0, x1) with the columns x0 <= x < x1 whose tap column x + i step is inside.
template <class Tap>
void forEachTap(int w, int h, int y, int step, const Tap& tap) {
  for (int j = -2; j <= 2; ++j) {
    const int yy = y + j * step;
    if (yy < 0 || yy >= h) continue;
    for (int i = -2; i <= 2; ++i) {
      const int x0 = std::max(0, -i * step), x1 = std::min(w, w - i * step);
      if (x0 < x1) tap(i, j, yy, x0, x1);
    }
  }
}

// Row buffers of one thread.
struct RowScratch {
  std::vector<float> nw, e, a, b, c, d, f, lp, scale;
  explicit RowScratch(int w) : nw(w), e(w), a(w), b(w), c(w), d(w), f(w), lp(w), scale(w) {}
};

// The extra sums of a first-order pass for the pixels of one row: the weights' moments in the
// tap offset (i, j), and the colour's and the variance's (w^2 V) first and second ones.
class PlaneSums {
 public:
  explicit PlaneSums(int w) {
    for (auto& v : m_) v.assign(w, 0.0f);
  }
  void clear() {
    for (auto& v : m_) std::fill(v.begin(), v.end(), 0.0f);
  }
  // Tap (i, j) of the pixels x0 <= x < x1, whose weights are wq[x] and colours at q0 + x.
  void add(int i, int j, int x0, int x1, const float* wq, size_t q0, const float* R, const float* G, const float* B, const float* V) {
    const float fi = float(i), fj = float(j);
    float* m[kCount];
    for (int c = 0; c < kCount; ++c) m[c] = m_[c].data();
#pragma GCC ivdep
    for (int x = x0; x < x1; ++x) {
      const size_t q = q0 + x;
      const float wi = wq[x] * fi, wj = wq[x] * fj, vv = wq[x] * wq[x] * V[q];
      m[kWi][x] += wi, m[kWj][x] += wj, m[kWii][x] += wi * fi, m[kWjj][x] += wj * fj, m[kWij][x] += wi * fj;
      m[kRi][x] += wi * R[q], m[kRj][x] += wj * R[q], m[kGi][x] += wi * G[q], m[kGj][x] += wj * G[q];
      m[kBi][x] += wi * B[q], m[kBj][x] += wj * B[q];
      m[kVi][x] += vv * fi, m[kVj][x] += vv * fj, m[kVii][x] += vv * fi * fi, m[kVjj][x] += vv * fj * fj, m[kVij][x] += vv * fi * fj;
    }
  }
  // The plane a + b i + c j fitted to pixel x's taps by weighted least squares, at (0, 0), per
  // channel, and its variance; s*: the zeroth-order sums of w, w R, w G, w B and w^2 V. False
  // (the caller keeps the weighted mean) where the plane is not determined, as on a 1-px rim
  // whose taps lie on one line, or its variance exceeds maxInflation x the mean's, as where the
  // taps bunch on one side and the plane would extrapolate far.
  bool fit(int x, float sw, float sr, float sg, float sb, float sv, double maxInflation, float& r, float& g, float& b, float& var) const {
    auto at = [&](int c) { return double(m_[c][x]); };
    const double s0 = sw, si = at(kWi), sj = at(kWj), sii = at(kWii), sjj = at(kWjj), sij = at(kWij);
    // The first row of the inverse normal matrix (symmetric): the equivalent kernel k0 + ki i + kj j.
    const double c0 = sii * sjj - sij * sij, ci = sij * sj - si * sjj, cj = si * sij - sii * sj;
    const double det = s0 * c0 + si * ci + sj * cj;
    if (!(det > 1e-9 * s0 * s0 * s0)) return false;
    const double k0 = c0 / det, ki = ci / det, kj = cj / det;
    const double v = k0 * k0 * sv + ki * ki * at(kVii) + kj * kj * at(kVjj) + 2 * (k0 * ki * at(kVi) + k0 * kj * at(kVj) + ki * kj * at(kVij));
    if (!(v <= maxInflation * sv / (s0 * s0))) return false;
    // Light is not negative: a plane extrapolated below 0 (towards a dark corner) stops at 0.
    r = float(std::max(0.0, k0 * sr + ki * at(kRi) + kj * at(kRj)));
    g = float(std::max(0.0, k0 * sg + ki * at(kGi) + kj * at(kGj)));
    b = float(std::max(0.0, k0 * sb + ki * at(kBi) + kj * at(kBj)));
    var = float(std::max(0.0, v));
    return true;
  }

 private:
  enum { kWi, kWj, kWii, kWjj, kWij, kRi, kRj, kGi, kGj, kBi, kBj, kVi, kVj, kVii, kVjj, kVij, kCount };
  std::vector<float> m_[kCount];
};

// One a-trous pass with a 5x5 B3-spline kernel at `step` px; sigmaScale: per pixel, 1 + m / own
// samples (DenoiseSettings::colorSigma; the same in every pass). Per pixel, taps are summed in
// the same order (rows of the kernel, then columns) whatever the vector width. FirstOrder: the
// result is the weighted plane fit (PlaneSums::fit) instead of the weighted mean.
template <bool FirstOrder>
Planes atrousPass(const Planes& in, const Guides& guide, const std::vector<float>& sigmaScale, int step, const DenoiseSettings& s) {
  const int w = in.w, h = in.h;
  Planes out = in;
  const float invColor = 1.0f / float(s.colorSigma);
  const GuideWeight guideWeight(s);
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    RowScratch t(w);
    PlaneSums ps(FirstOrder ? w : 0);
    float *nw = t.nw.data(), *e = t.e.data(), *sw = t.a.data(), *sr = t.b.data(), *sg = t.c.data(), *sb = t.d.data(), *sv = t.f.data();
    float *lp = t.lp.data(), *colorScale = t.scale.data();
    const float *R = in.r.data(), *G = in.g.data(), *B = in.b.data(), *V = in.var.data();
    for (int y = rows.begin(); y != rows.end(); ++y) {
      const size_t p0 = size_t(y) * w;
      if constexpr (FirstOrder) ps.clear();
      for (int x = 0; x < w; ++x) {
        // The variance at p, blurred over 3x3 (one noisy estimate must not decide alone).
        float v = 0, vw = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int xx = std::clamp(x + dx, 0, w - 1), yy = std::clamp(y + dy, 0, h - 1);
            const float kw = (dx == 0 ? 2.0f : 1.0f) * (dy == 0 ? 2.0f : 1.0f);
            v += kw * V[size_t(yy) * w + xx], vw += kw;
          }
        lp[x] = lum(R[p0 + x], G[p0 + x], B[p0 + x]);
        colorScale[x] = invColor / (sigmaScale[p0 + x] * (std::sqrt(std::max(0.0f, v / vw)) + 1e-4f));
        sw[x] = sr[x] = sg[x] = sb[x] = sv[x] = 0;
      }
      forEachTap(w, h, y, step, [&](int i, int j, int yy, int x0, int x1) {
        guideWeight.row(guide, y, yy, i, j, step, x0, x1, nw, e);
        const float k = kB3[i + 2] * kB3[j + 2];
        const size_t q0 = size_t(yy) * w + i * step;
        // Local copies of the pointers, and ivdep: the row buffers and planes do not overlap
        // (GCC would otherwise need more run-time overlap checks than it makes, and not vectorise).
        const float *tw = nw, *te = e, *tl = lp, *tc = colorScale;
        float *aw = sw, *ar = sr, *ag = sg, *ab = sb, *av = sv;
#pragma GCC ivdep
        for (int x = x0; x < x1; ++x) {
          const size_t q = q0 + x;
          const float ee = te[x] + std::abs(tl[x] - lum(R[q], G[q], B[q])) * tc[x];
          const float wq = k * guidedWeight(tw[x], ee);
          // A zero weight adds (+-)0: the planes are finite (denoiseImage), so as if skipped.
          aw[x] += wq, ar[x] += wq * R[q], ag[x] += wq * G[q], ab[x] += wq * B[q], av[x] += wq * wq * V[q];
          if constexpr (FirstOrder) nw[x] = wq;  // for the plane's sums below (the guide weight is not read again)
        }
        if constexpr (FirstOrder) ps.add(i, j, x0, x1, tw, q0, R, G, B, V);
      });
      for (int x = 0; x < w; ++x)
        if (sw[x] > 0) {
          const size_t p = p0 + x;
          if constexpr (FirstOrder)
            if (ps.fit(x, sw[x], sr[x], sg[x], sb[x], sv[x], s.firstOrderMaxInflation, out.r[p], out.g[p], out.b[p], out.var[p])) continue;
          out.r[p] = sr[x] / sw[x], out.g[p] = sg[x] / sw[x], out.b[p] = sb[x] / sw[x], out.var[p] = sv[x] / (sw[x] * sw[x]);
        }
    }
  });
  return out;
}

// A pixel with a single own-layer sample has no sample variance of its own (the tracer writes
// 0): the spread of its neighbours' luminance over the 5x5 step-1 kernel, under the guide
// weights, stands in for it.
void singleSampleVariance(Planes& pl, const Guides& guide, const ImageF& ownSamples, const DenoiseSettings& s) {
  const int w = pl.w, h = pl.h;
  const GuideWeight guideWeight(s);
  std::vector<float> var = pl.var;
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    RowScratch t(w);
    float *nw = t.nw.data(), *e = t.e.data(), *sw = t.a.data(), *sl = t.b.data(), *sl2 = t.c.data();
    for (int y = rows.begin(); y != rows.end(); ++y) {
      const size_t p0 = size_t(y) * w;
      if (std::find(ownSamples.pixels.begin() + p0, ownSamples.pixels.begin() + p0 + w, 1.0f) == ownSamples.pixels.begin() + p0 + w) continue;
      std::fill(sw, sw + w, 0.0f), std::fill(sl, sl + w, 0.0f), std::fill(sl2, sl2 + w, 0.0f);
      forEachTap(w, h, y, 1, [&](int i, int j, int yy, int x0, int x1) {
        guideWeight.row(guide, y, yy, i, j, 1, x0, x1, nw, e);
        const float k = kB3[i + 2] * kB3[j + 2];
        const size_t q0 = size_t(yy) * w + i;
        const float *R = pl.r.data(), *G = pl.g.data(), *B = pl.b.data(), *tw = nw, *te = e;
        float *aw = sw, *al = sl, *al2 = sl2;
#pragma GCC ivdep
        for (int x = x0; x < x1; ++x) {
          const float wq = k * guidedWeight(tw[x], te[x]), lq = lum(R[q0 + x], G[q0 + x], B[q0 + x]);
          aw[x] += wq, al[x] += wq * lq, al2[x] += wq * lq * lq;
        }
      });
      for (int x = 0; x < w; ++x)
        if (ownSamples.pixels[p0 + x] == 1.0f && sw[x] > 0) var[p0 + x] = std::max(0.0f, sl2[x] / sw[x] - (sl[x] / sw[x]) * (sl[x] / sw[x]));
    }
  });
  pl.var = std::move(var);
}

}  // namespace

std::vector<float> poolingShare(const PixelFeatures& f, const std::vector<int32_t>& instance, const DenoiseSettings& s) {
  const int w = f.depth.width, h = f.depth.height;
  const Guides guide = makeGuides(f, instance);
  const GuideWeight guideWeight(s);
  std::vector<float> share(size_t(w) * h, 1.0f);
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    RowScratch t(w);
    float *nw = t.nw.data(), *e = t.e.data(), *sum = t.a.data();
    for (int y = rows.begin(); y != rows.end(); ++y) {
      std::fill(sum, sum + w, 0.0f);
      for (int step : {1, 2})
        forEachTap(w, h, y, step, [&](int i, int j, int yy, int x0, int x1) {
          guideWeight.row(guide, y, yy, i, j, step, x0, x1, nw, e);
          const float k = kB3[i + 2] * kB3[j + 2];
          for (int x = x0; x < x1; ++x) sum[x] += k * guidedWeight(nw[x], e[x]);
        });
      for (int x = 0; x < w; ++x) share[size_t(y) * w + x] = 0.5f * sum[x];
    }
  });
  return share;
}

ImageF denoiseImage(const ImageF& color, const PixelFeatures& f, const std::vector<int32_t>& instance, const DenoiseSettings& s) {
  const int w = color.width, h = color.height;
  if (color.channels < 3 || f.albedo.width != w || f.albedo.height != h || f.normal.width != w || f.depth.width != w ||
      f.variance.width != w || (!instance.empty() && instance.size() != size_t(w) * h))
    throw std::invalid_argument("denoiseImage: colour, features and ids differ in size");
  const bool layered = f.ownShare.width == w && f.ownShare.height == h && f.other.width == w;
  Planes pl;
  pl.w = w, pl.h = h;
  const size_t n = size_t(w) * h;
  pl.r.resize(n), pl.g.resize(n), pl.b.resize(n), pl.var.resize(n);
  std::vector<float> sigmaScale(n, 1.0f);
  const bool counted = f.ownSamples.width == w && f.ownSamples.height == h;
  const double sigmaSamples = colorSigmaSampleCount(s, f.spp);
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const size_t p = size_t(y) * w + x;
      const float ar = std::max(kMinAlbedo, f.albedo.at(x, y, 0)), ag = std::max(kMinAlbedo, f.albedo.at(x, y, 1));
      const float ab = std::max(kMinAlbedo, f.albedo.at(x, y, 2));
      const float own = layered ? f.ownShare.at(x, y) : 1.0f;
      auto ownLayer = [&](int c) { return own > 0 ? (color.at(x, y, c) - (layered ? f.other.at(x, y, c) : 0.0f)) / own : 0.0f; };
      // Finite planes: the filter adds a zero-weight tap's colour times 0 instead of skipping it.
      auto finite = [](float v) { return std::isfinite(v) ? v : 0.0f; };
      pl.r[p] = finite(ownLayer(0) / ar), pl.g[p] = finite(ownLayer(1) / ag), pl.b[p] = finite(ownLayer(2) / ab);
      const float la = lum(ar, ag, ab);
      pl.var[p] = finite(f.variance.at(x, y) / (la * la));
      if (counted) sigmaScale[p] = float(1 + sigmaSamples / std::max(1.0f, f.ownSamples.at(x, y)));
    }
  });
  Guides guide = makeGuides(f, instance);
  if (layered)  // a pixel without own-layer samples has no own colour: no other pixel uses it
    for (size_t p = 0; p < n; ++p)
      if (f.ownShare.pixels[p] <= 0) guide.id[p] = kNoLayer;
  if (counted) singleSampleVariance(pl, guide, f.ownSamples, s);
  for (int i = 0; i < s.passes; ++i)
    pl = i < s.firstOrderPasses ? atrousPass<true>(pl, guide, sigmaScale, 1 << i, s) : atrousPass<false>(pl, guide, sigmaScale, 1 << i, s);
  ImageF out = color;
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const size_t p = size_t(y) * w + x;
      const float own = layered ? f.ownShare.at(x, y) : 1.0f;
      if (own <= 0) continue;  // nothing of its own layer: the colour as traced
      for (int c = 0; c < 3; ++c)
        out.at(x, y, c) = own * (c == 0 ? pl.r[p] : c == 1 ? pl.g[p] : pl.b[p]) * std::max(kMinAlbedo, f.albedo.at(x, y, c)) +
                          (layered ? f.other.at(x, y, c) : 0.0f);
    }
  });
  return out;
}

}  // namespace binsynth
