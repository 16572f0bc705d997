#pragma once
// exp(x) for float x <= 0, as plain arithmetic the compiler can vectorise (a call to the C
// library's expf cannot be): x = n ln2 + r with |r| <= ln2 / 2, a degree-6 polynomial for e^r
// (the Cephes expf coefficients) and 2^n from the exponent bits. Within 2 ulp of std::exp down
// to x = -87 (below, 0); exp(0) = 1 exactly. Being arithmetic only, the result is the same
// on every x86-64 machine (the C library picks an FMA or SSE2 variant per CPU).
#include <cstdint>
#include <cstring>

namespace binsynth {

inline float expNonPositive(float x) {
  const bool underflow = x < -87.0f;
  x = underflow ? -87.0f : x;
  // n = round(x / ln2) (x <= 0: truncating 0.5 - x / ln2 floors it).
  const int32_t n = -static_cast<int32_t>(0.5f - x * 1.44269504088896341f);
  const float fn = static_cast<float>(n);
  const float r = (x - fn * 0.693359375f) - fn * -2.12194440e-4f;  // ln2 split in two: r exact
  const float z = r * r;
  float p = 1.9875691500e-4f;
  p = p * r + 1.3981999507e-3f;
  p = p * r + 8.3334519073e-3f;
  p = p * r + 4.1665795894e-2f;
  p = p * r + 1.6666665459e-1f;
  p = p * r + 5.0000001201e-1f;
  const float er = p * z + r + 1.0f;
  const int32_t bits = (n + 127) << 23;  // 2^n, n in [-126, 0]
  float scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return underflow ? 0.0f : er * scale;
}

}  // namespace binsynth
