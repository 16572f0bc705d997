#include "image/augment.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

namespace binsynth {

namespace {

uint8_t clamp8(double v) { return static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L)); }

// A value per channel (with probability perChannel) or one for all three.
std::array<double, 3> drawValues(Rng& rng, double lo, double hi, double perChannel) {
  std::array<double, 3> v;
  if (rng.uniform() < perChannel)
    for (double& x : v) x = rng.uniform(lo, hi);
  else
    v.fill(rng.uniform(lo, hi));
  return v;
}

// Per-pixel maps of the three kinds of colour change.
class PointOp : public ImageAugmentation {
 public:
  PointOp(const AugmentParams& p, std::function<double(double, double)> f) : p_(p), f_(std::move(f)) {}
  void apply(ImageU8& img, Rng& rng) const override {
    const std::array<double, 3> v = drawValues(rng, p_.lo, p_.hi, p_.perChannel);
    uint8_t lut[3][256];
    for (int c = 0; c < 3; ++c)
      for (int x = 0; x < 256; ++x) lut[c][x] = clamp8(f_(x, v[c]));
    for (size_t i = 0; i < img.pixels.size(); i += 3)
      for (int c = 0; c < 3; ++c) img.pixels[i + c] = lut[c][img.pixels[i + c]];
  }

 private:
  AugmentParams p_;
  std::function<double(double, double)> f_;
};

// Separable Gaussian with sigma ~ U(lo, hi), radius ceil(3 sigma), edges clamped.
class GaussianBlur : public ImageAugmentation {
 public:
  explicit GaussianBlur(const AugmentParams& p) : p_(p) {}
  void apply(ImageU8& img, Rng& rng) const override {
    const double sigma = rng.uniform(p_.lo, p_.hi);
    if (sigma < 0.1) return;
    const int r = static_cast<int>(std::ceil(3 * sigma));
    std::vector<double> k(2 * r + 1);
    double sum = 0;
    for (int i = -r; i <= r; ++i) sum += k[i + r] = std::exp(-0.5 * i * i / (sigma * sigma));
    for (double& x : k) x /= sum;
    std::vector<float> tmp(img.pixels.size());
    const int W = img.width, H = img.height;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        for (int c = 0; c < 3; ++c) {
          double s = 0;
          for (int i = -r; i <= r; ++i) s += k[i + r] * img.at(std::clamp(x + i, 0, W - 1), y, c);
          tmp[(static_cast<size_t>(y) * W + x) * 3 + c] = static_cast<float>(s);
        }
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        for (int c = 0; c < 3; ++c) {
          double s = 0;
          for (int i = -r; i <= r; ++i) s += k[i + r] * tmp[(static_cast<size_t>(std::clamp(y + i, 0, H - 1)) * W + x) * 3 + c];
          img.at(x, y, c) = clamp8(s);
        }
  }

 private:
  AugmentParams p_;
};

// The mean along a line of length L ~ U(lo, hi) pixels at a uniform angle (camera shake).
class MotionBlur : public ImageAugmentation {
 public:
  explicit MotionBlur(const AugmentParams& p) : p_(p) {}
  void apply(ImageU8& img, Rng& rng) const override {
    const int len = static_cast<int>(std::lround(rng.uniform(p_.lo, p_.hi)));
    const double angle = rng.uniform(0, 2 * 3.14159265358979323846);
    if (len < 2) return;
    std::vector<std::pair<int, int>> taps;
    for (int i = 0; i < len; ++i) {
      const double s = i - (len - 1) / 2.0;
      taps.emplace_back(static_cast<int>(std::lround(s * std::cos(angle))), static_cast<int>(std::lround(s * std::sin(angle))));
    }
    const ImageU8 src = img;
    const int W = img.width, H = img.height;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        for (int c = 0; c < 3; ++c) {
          int s = 0;
          for (const auto& [dx, dy] : taps) s += src.at(std::clamp(x + dx, 0, W - 1), std::clamp(y + dy, 0, H - 1), c);
          img.at(x, y, c) = clamp8(double(s) / len);
        }
  }

 private:
  AugmentParams p_;
};

// Zero-mean Gaussian noise, sigma ~ U(lo, hi) (8-bit units), per channel or the same for all.
class AdditiveNoise : public ImageAugmentation {
 public:
  explicit AdditiveNoise(const AugmentParams& p) : p_(p) {}
  void apply(ImageU8& img, Rng& rng) const override {
    const double sigma = rng.uniform(p_.lo, p_.hi);
    const bool perChannel = rng.uniform() < p_.perChannel;
    auto gauss = [&]() {  // Box-Muller
      const double u1 = std::max(rng.uniform(), 1e-300), u2 = rng.uniform();
      return std::sqrt(-2 * std::log(u1)) * std::cos(2 * 3.14159265358979323846 * u2);
    };
    for (size_t i = 0; i < img.pixels.size(); i += 3) {
      const double shared = sigma * gauss();
      for (int c = 0; c < 3; ++c) img.pixels[i + c] = clamp8(img.pixels[i + c] + (perChannel ? sigma * gauss() : shared));
    }
  }

 private:
  AugmentParams p_;
};

// Black rectangles: the image is cut into cells of `size` x its larger side; each cell is dropped
// with probability ~ U(lo, hi).
class CoarseDropout : public ImageAugmentation {
 public:
  explicit CoarseDropout(const AugmentParams& p) : p_(p) {}
  void apply(ImageU8& img, Rng& rng) const override {
    const double fraction = rng.uniform(p_.lo, p_.hi);
    const int cell = std::max(1, static_cast<int>(std::lround(p_.size * std::max(img.width, img.height))));
    const int cw = (img.width + cell - 1) / cell, ch = (img.height + cell - 1) / cell;
    std::vector<uint8_t> drop(static_cast<size_t>(cw) * ch);
    for (auto& d : drop) d = rng.uniform() < fraction;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        if (drop[static_cast<size_t>(y / cell) * cw + x / cell])
          for (int c = 0; c < 3; ++c) img.at(x, y, c) = 0;
  }

 private:
  AugmentParams p_;
};

// 255 - v, each channel with probability channelProbability.
class Invert : public ImageAugmentation {
 public:
  explicit Invert(const AugmentParams& p) : p_(p) {}
  void apply(ImageU8& img, Rng& rng) const override {
    bool flip[3];
    for (bool& f : flip) f = rng.uniform() < p_.channelProbability;
    for (size_t i = 0; i < img.pixels.size(); i += 3)
      for (int c = 0; c < 3; ++c)
        if (flip[c]) img.pixels[i + c] = static_cast<uint8_t>(255 - img.pixels[i + c]);
  }

 private:
  AugmentParams p_;
};

using Factory = std::function<std::unique_ptr<ImageAugmentation>(const AugmentParams&)>;

const std::map<std::string, Factory>& factories() {
  static const std::map<std::string, Factory> f = {
      {"gaussian_blur", [](const AugmentParams& p) { return std::make_unique<GaussianBlur>(p); }},
      {"motion_blur", [](const AugmentParams& p) { return std::make_unique<MotionBlur>(p); }},
      {"add", [](const AugmentParams& p) { return std::make_unique<PointOp>(p, [](double x, double v) { return x + v; }); }},
      {"multiply", [](const AugmentParams& p) { return std::make_unique<PointOp>(p, [](double x, double v) { return x * v; }); }},
      {"contrast", [](const AugmentParams& p) { return std::make_unique<PointOp>(p, [](double x, double v) { return 128 + v * (x - 128); }); }},
      {"noise", [](const AugmentParams& p) { return std::make_unique<AdditiveNoise>(p); }},
      {"coarse_dropout", [](const AugmentParams& p) { return std::make_unique<CoarseDropout>(p); }},
      {"invert", [](const AugmentParams& p) { return std::make_unique<Invert>(p); }},
  };
  return f;
}

}  // namespace

const std::vector<std::string>& augmentationTypes() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [k, v] : factories()) n.push_back(k);
    return n;
  }();
  return names;
}

std::unique_ptr<ImageAugmentation> makeAugmentation(const AugmentParams& p) {
  const auto it = factories().find(p.type);
  if (it == factories().end()) throw std::invalid_argument("unknown augmentation '" + p.type + "'");
  if (!(p.probability >= 0 && p.probability <= 1)) throw std::invalid_argument("p must be in [0, 1]");
  if (!(p.lo <= p.hi)) throw std::invalid_argument("the range's low end exceeds its high end");
  return it->second(p);
}

AugmentationPipeline::AugmentationPipeline(const std::vector<AugmentParams>& ops) {
  for (const AugmentParams& p : ops) ops_.emplace_back(p.probability, std::shared_ptr<const ImageAugmentation>(makeAugmentation(p)));
}

void AugmentationPipeline::apply(ImageU8& rgb, Rng& rng) const {
  for (const auto& [p, op] : ops_) {
    // Each operation gets its own stream from the image's: what one draws never shifts another.
    Rng opRng(rng.nextU32() | (static_cast<uint64_t>(rng.nextU32()) << 32));
    if (opRng.uniform() < p) op->apply(rgb, opRng);
  }
}

}  // namespace binsynth
