#pragma once
// sin and cos of one angle together, as plain arithmetic: Taylor polynomials on |t| <= pi/4
// after reducing x by multiples of pi/2 (pi/2 split in two parts, as fdlibm does, so that the
// reduced angle keeps full precision). Within 4e-16 of the C library's values for |x| <= 1000
// (the samplers' angles lie in [-pi, 4 pi]). Being arithmetic only, the result is the same on
// every x86-64 machine, where the C library picks an FMA, AVX or SSE2 variant of sin and cos
// per CPU; in perf samples of the path tracer it costs about what glibc's sincos did.

namespace binsynth {

struct SinCos {
  double sin = 0, cos = 1;
};

// |t| <= pi/4. The first left-out terms, t^17 / 17! and t^18 / 18!, are below 5e-17 there.
inline SinCos sinCosQuarter(double t) {
  const double t2 = t * t;
  double s = -1.0 / 1307674368000.0;  // -1 / 15!
  s = s * t2 + 1.0 / 6227020800.0;
  s = s * t2 - 1.0 / 39916800.0;
  s = s * t2 + 1.0 / 362880.0;
  s = s * t2 - 1.0 / 5040.0;
  s = s * t2 + 1.0 / 120.0;
  s = s * t2 - 1.0 / 6.0;
  double c = 1.0 / 20922789888000.0;  // 1 / 16!
  c = c * t2 - 1.0 / 87178291200.0;
  c = c * t2 + 1.0 / 479001600.0;
  c = c * t2 - 1.0 / 3628800.0;
  c = c * t2 + 1.0 / 40320.0;
  c = c * t2 - 1.0 / 720.0;
  c = c * t2 + 1.0 / 24.0;
  c = c * t2 - 0.5;
  return {t + t * t2 * s, 1.0 + t2 * c};
}

// Any x with |x| <= 1000 (beyond, the reduction loses digits and, past 1600, n is wrong).
inline SinCos sinCos(double x) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kPiO2Hi = 1.57079632673412561417;   // pi/2's first 33 bits: n * kPiO2Hi is exact
  constexpr double kPiO2Lo = 6.07710050650619224932e-11;  // pi/2 - kPiO2Hi
  // n = round(x / (pi/2)): truncating a positive number floors it (a conversion, no branch).
  const long ni = static_cast<long>(x * kTwoOverPi + 1024.5) - 1024;
  const double n = static_cast<double>(ni);
  const SinCos r = sinCosQuarter((x - n * kPiO2Hi) - n * kPiO2Lo);
  // Quadrant q: (sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s) for q = 0..3. Chosen by index
  // and sign, not by branches (q is random in the samplers: a branch would be mispredicted).
  const unsigned q = static_cast<unsigned>(ni & 3);
  const double v[2] = {r.sin, r.cos};
  const double signSin = 1.0 - 2.0 * double((q >> 1) & 1), signCos = 1.0 - 2.0 * double(((q + 1) >> 1) & 1);
  return {signSin * v[q & 1], signCos * v[(q & 1) ^ 1]};
}

}  // namespace binsynth
