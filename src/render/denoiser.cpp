#include "render/denoiser.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace binsynth {

namespace {

constexpr float kMinAlbedo = 0.01f;  // demodulation floor: black parts keep a finite irradiance
constexpr int32_t kNoLayer = -2147483647 - 1;

struct Planes {
  int w = 0, h = 0;
  std::vector<float> r, g, b, var;  // demodulated colour and its luminance variance
};

float lum(float r, float g, float b) { return 0.2126f * r + 0.7152f * g + 0.0722f * b; }

// The guides of one pixel, read once per pass.
struct Guide {
  float nx, ny, nz, z, ar, ag, ab, dzdx, dzdy;
  int32_t id;
};

std::vector<Guide> makeGuides(const PixelFeatures& f, const std::vector<int32_t>& instance) {
  const int w = f.depth.width, h = f.depth.height;
  std::vector<Guide> g(size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      Guide& q = g[size_t(y) * w + x];
      q.nx = f.normal.at(x, y, 0), q.ny = f.normal.at(x, y, 1), q.nz = f.normal.at(x, y, 2);
      const float len = std::sqrt(q.nx * q.nx + q.ny * q.ny + q.nz * q.nz);
      if (len > 0) q.nx /= len, q.ny /= len, q.nz /= len;
      q.z = f.depth.at(x, y);
      q.ar = f.albedo.at(x, y, 0), q.ag = f.albedo.at(x, y, 1), q.ab = f.albedo.at(x, y, 2);
      q.id = instance.empty() ? 0 : instance[size_t(y) * w + x];
    }
  // Depth gradient per pixel (the smaller one-sided difference within the same instance), so
  // that a tilted plane's depth change along the filter footprint is not taken for an edge.
  auto slope = [&](int x, int y, int dx, int dy) {
    const Guide& c = g[size_t(y) * w + x];
    float best = 1e30f;
    for (int s : {-1, 1}) {
      const int xx = x + s * dx, yy = y + s * dy;
      if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
      const Guide& n = g[size_t(yy) * w + xx];
      if (n.id == c.id) best = std::min(best, std::abs(n.z - c.z));
    }
    return best < 1e29f ? best : 0.0f;
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      Guide& q = g[size_t(y) * w + x];
      q.dzdx = slope(x, y, 1, 0), q.dzdy = slope(x, y, 0, 1);
    }
  return g;
}

constexpr float kB3[5] = {1.0f / 16, 1.0f / 4, 3.0f / 8, 1.0f / 4, 1.0f / 16};  // the a-trous kernel

// The weight the guides alone give q = p + step (i, j): ids, normals, depth, albedo.
struct GuideWeight {
  float invDepth, invAlbedo2;
  int normalSquarings;
  explicit GuideWeight(const DenoiseSettings& s)
      : invDepth(1.0f / float(s.depthSigma)), invAlbedo2(1.0f / float(s.albedoSigma * s.albedoSigma)),
        normalSquarings(std::max(0, int(std::lround(std::log2(std::max(1.0, s.normalPower)))))) {}
  // The weight as nw exp(-e), false where it is 0 (another id, normals turned away): the filter
  // adds the colour's exponent to e and takes one exp.
  bool factors(const Guide& gp, const Guide& gq, int i, int j, int step, float& nw, float& e) const {
    if (gq.id != gp.id) return false;
    nw = std::max(0.0f, gp.nx * gq.nx + gp.ny * gq.ny + gp.nz * gq.nz);
    if (gp.z <= 0 || gq.z <= 0) nw = gp.z <= 0 && gq.z <= 0 ? 1.0f : 0.0f;  // escaped rays only with each other
    for (int n = 0; n < normalSquarings; ++n) nw *= nw;
    if (nw < 1e-6f) return false;
    const float dzExpected = (gp.dzdx * std::abs(i) + gp.dzdy * std::abs(j)) * float(step) + 1e-3f * gp.z;
    const float da = (gp.ar - gq.ar) * (gp.ar - gq.ar) + (gp.ag - gq.ag) * (gp.ag - gq.ag) + (gp.ab - gq.ab) * (gp.ab - gq.ab);
    const float dz = std::abs(gp.z - gq.z);  // 0 between two escaped rays, whose dzExpected is 0 too
    e = (dz > 0 ? dz * invDepth / dzExpected : 0.0f) + da * invAlbedo2;
    return true;
  }
  float operator()(const Guide& gp, const Guide& gq, int i, int j, int step) const {
    float nw, e;
    return factors(gp, gq, i, j, step, nw, e) ? weight(nw, e) : 0.0f;
  }
  // nw exp(-e); 0 beyond e = 40 (below 5e-18 of nw), without calling exp.
  static float weight(float nw, float e) { return e < 40.0f ? nw * std::exp(-e) : 0.0f; }
};

// One a-trous pass with a 5x5 B3-spline kernel at `step` px; sigmaScale: per pixel, 1 +
// colorSigmaSamples / own samples (the same in every pass).
Planes atrousPass(const Planes& in, const std::vector<Guide>& guide, const std::vector<float>& sigmaScale, int step, const DenoiseSettings& s) {
  const int w = in.w, h = in.h;
  Planes out = in;
  const float invColor = 1.0f / float(s.colorSigma);
  const GuideWeight guideWeight(s);
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y)
      for (int x = 0; x < w; ++x) {
        const size_t p = size_t(y) * w + x;
        const Guide& gp = guide[p];
        // The variance at p, blurred over 3x3 (one noisy estimate must not decide alone).
        float v = 0, vw = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int xx = std::clamp(x + dx, 0, w - 1), yy = std::clamp(y + dy, 0, h - 1);
            const float kw = (dx == 0 ? 2.0f : 1.0f) * (dy == 0 ? 2.0f : 1.0f);
            v += kw * in.var[size_t(yy) * w + xx], vw += kw;
          }
        const float lp = lum(in.r[p], in.g[p], in.b[p]);
        const float colorScale = invColor / (sigmaScale[p] * (std::sqrt(std::max(0.0f, v / vw)) + 1e-4f));
        float sw = 0, sr = 0, sg = 0, sb = 0, sv = 0;
        for (int j = -2; j <= 2; ++j) {
          const int yy = y + j * step;
          if (yy < 0 || yy >= h) continue;
          for (int i = -2; i <= 2; ++i) {
            const int xx = x + i * step;
            if (xx < 0 || xx >= w) continue;
            const size_t q = size_t(yy) * w + xx;
            float nw, e;
            if (!guideWeight.factors(gp, guide[q], i, j, step, nw, e)) continue;
            e += std::abs(lp - lum(in.r[q], in.g[q], in.b[q])) * colorScale;
            const float wq = kB3[i + 2] * kB3[j + 2] * GuideWeight::weight(nw, e);
            if (wq == 0.0f) continue;
            sw += wq, sr += wq * in.r[q], sg += wq * in.g[q], sb += wq * in.b[q], sv += wq * wq * in.var[q];
          }
        }
        if (sw > 0) out.r[p] = sr / sw, out.g[p] = sg / sw, out.b[p] = sb / sw, out.var[p] = sv / (sw * sw);
      }
  });
  return out;
}

// A pixel with a single own-layer sample has no sample variance of its own (the tracer writes
// 0): the spread of its neighbours' luminance over the 5x5 step-1 kernel, under the guide
// weights, stands in for it.
void singleSampleVariance(Planes& pl, const std::vector<Guide>& guide, const ImageF& ownSamples, const DenoiseSettings& s) {
  const int w = pl.w, h = pl.h;
  const GuideWeight guideWeight(s);
  std::vector<float> var = pl.var;
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y)
      for (int x = 0; x < w; ++x) {
        const size_t p = size_t(y) * w + x;
        if (ownSamples.pixels[p] != 1.0f) continue;
        const Guide& gp = guide[p];
        float sw = 0, sl = 0, sl2 = 0;
        for (int j = -2; j <= 2; ++j)
          for (int i = -2; i <= 2; ++i) {
            const int xx = x + i, yy = y + j;
            if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
            const size_t q = size_t(yy) * w + xx;
            const float wq = kB3[i + 2] * kB3[j + 2] * guideWeight(gp, guide[q], i, j, 1);
            const float l = lum(pl.r[q], pl.g[q], pl.b[q]);
            sw += wq, sl += wq * l, sl2 += wq * l * l;
          }
        if (sw > 0) var[p] = std::max(0.0f, sl2 / sw - (sl / sw) * (sl / sw));
      }
  });
  pl.var = std::move(var);
}

}  // namespace

std::vector<float> poolingShare(const PixelFeatures& f, const std::vector<int32_t>& instance, const DenoiseSettings& s) {
  const int w = f.depth.width, h = f.depth.height;
  const std::vector<Guide> guide = makeGuides(f, instance);
  const GuideWeight guideWeight(s);
  std::vector<float> share(size_t(w) * h, 1.0f);
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y)
      for (int x = 0; x < w; ++x) {
        const Guide& gp = guide[size_t(y) * w + x];
        float sum = 0;
        for (int step : {1, 2})
          for (int j = -2; j <= 2; ++j)
            for (int i = -2; i <= 2; ++i) {
              const int xx = x + i * step, yy = y + j * step;
              if (xx >= 0 && yy >= 0 && xx < w && yy < h) sum += kB3[i + 2] * kB3[j + 2] * guideWeight(gp, guide[size_t(yy) * w + xx], i, j, step);
            }
        share[size_t(y) * w + x] = 0.5f * sum;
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
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t p = size_t(y) * w + x;
      const float ar = std::max(kMinAlbedo, f.albedo.at(x, y, 0)), ag = std::max(kMinAlbedo, f.albedo.at(x, y, 1));
      const float ab = std::max(kMinAlbedo, f.albedo.at(x, y, 2));
      const float own = layered ? f.ownShare.at(x, y) : 1.0f;
      auto ownLayer = [&](int c) { return own > 0 ? (color.at(x, y, c) - (layered ? f.other.at(x, y, c) : 0.0f)) / own : 0.0f; };
      pl.r[p] = ownLayer(0) / ar, pl.g[p] = ownLayer(1) / ag, pl.b[p] = ownLayer(2) / ab;
      const float la = lum(ar, ag, ab);
      pl.var[p] = f.variance.at(x, y) / (la * la);
      if (counted) sigmaScale[p] = float(1 + s.colorSigmaSamples / std::max(1.0f, f.ownSamples.at(x, y)));
    }
  std::vector<Guide> guide = makeGuides(f, instance);
  if (layered)  // a pixel without own-layer samples has no own colour: no other pixel uses it
    for (size_t p = 0; p < n; ++p)
      if (f.ownShare.pixels[p] <= 0) guide[p].id = kNoLayer;
  if (counted) singleSampleVariance(pl, guide, f.ownSamples, s);
  for (int i = 0; i < s.passes; ++i) pl = atrousPass(pl, guide, sigmaScale, 1 << i, s);
  ImageF out = color;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t p = size_t(y) * w + x;
      const float own = layered ? f.ownShare.at(x, y) : 1.0f;
      if (own <= 0) continue;  // nothing of its own layer: the colour as traced
      for (int c = 0; c < 3; ++c)
        out.at(x, y, c) = own * (c == 0 ? pl.r[p] : c == 1 ? pl.g[p] : pl.b[p]) * std::max(kMinAlbedo, f.albedo.at(x, y, c)) +
                          (layered ? f.other.at(x, y, c) : 0.0f);
    }
  return out;
}

}  // namespace binsynth
