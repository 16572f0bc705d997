#include "core/normal_stream.h"

#include <cmath>

namespace binsynth {

namespace {

constexpr double kR = 3.442619855899;  // where the tail starts

struct ZigguratTables {
  ZigguratTables() {
    const double m = 16777216.0;  // 2^24: the value's 25 signed bits
    double dn = kR, tn = dn;
    const double vn = 9.91256303526217e-3, q = vn / std::exp(-0.5 * dn * dn);  // each layer's area
    k[0] = static_cast<uint32_t>((dn / q) * m), k[1] = 0;
    w[0] = q / m, w[127] = dn / m;
    f[0] = 1.0, f[127] = std::exp(-0.5 * dn * dn);
    for (int i = 126; i >= 1; --i) {
      dn = std::sqrt(-2.0 * std::log(vn / dn + std::exp(-0.5 * dn * dn)));
      k[i + 1] = static_cast<uint32_t>((dn / tn) * m);
      tn = dn;
      f[i] = std::exp(-0.5 * dn * dn);
      w[i] = dn / m;
    }
  }
  uint32_t k[128];
  double w[128], f[128];
};

const ZigguratTables kTables;

}  // namespace

double NormalStream::next() {
  const ZigguratTables& t = kTables;
  for (;;) {
    const uint32_t u = rng_.nextU32();
    const int i = static_cast<int>(u & 127);
    const int32_t h = static_cast<int32_t>(u) >> 7;  // signed, |h| < 2^24
    const uint32_t a = static_cast<uint32_t>(h < 0 ? -h : h);
    const double x = h * t.w[i];
    if (a < t.k[i]) return x;  // inside the layer's rectangle
    if (i == 0) {              // the tail beyond kR (Marsaglia's method)
      double tx, ty;
      do {
        tx = -std::log(uniform()) / kR;
        ty = -std::log(uniform());
      } while (ty + ty < tx * tx);
      return h > 0 ? kR + tx : -kR - tx;
    }
    if (t.f[i] + uniform() * (t.f[i - 1] - t.f[i]) < std::exp(-0.5 * x * x)) return x;  // under the curve in the wedge
  }
}

}  // namespace binsynth
