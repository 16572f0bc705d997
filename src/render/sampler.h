#pragma once
// Low-discrepancy samples keyed by (seed, pixel, sample index, dimension): shuffled, Owen-
// scrambled Sobol (0,2)-sequences, one independent 2D set per dimension pair (Burley 2020,
// "Practical Hash-based Owen Scrambling"). Any sample of any pixel can be regenerated alone,
// so images are identical for any thread count or tile order.
#include <cmath>
#include <cstdint>

#include "core/math.h"

namespace binsynth {

namespace sobol_detail {
inline uint32_t reverseBits(uint32_t x) {
  x = __builtin_bswap32(x);  // bytes in one instruction, then bits within bytes
  x = ((x & 0x0f0f0f0fu) << 4) | ((x & 0xf0f0f0f0u) >> 4);
  x = ((x & 0x33333333u) << 2) | ((x & 0xccccccccu) >> 2);
  x = ((x & 0x55555555u) << 1) | ((x & 0xaaaaaaaau) >> 1);
  return x;
}
inline uint32_t laineKarras(uint32_t x, uint32_t seed) {
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return x;
}
inline uint64_t mix64(uint64_t h) {  // murmur3's finaliser
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 33;
  return h;
}
inline uint32_t hash32(uint32_t a, uint32_t b) { return static_cast<uint32_t>(mix64((uint64_t(a) << 32) | b)); }
// First two Sobol dimensions: van der Corput (reverseBits), and the one of polynomial x + 1.
// Byte-wise tables of XORed direction numbers, bit-reversed (the Owen scramble works on
// reversed bits): four lookups instead of a loop over 32 bits.
struct Sobol1Tables {
  uint32_t t[4][256];
  Sobol1Tables() {
    uint32_t dir[32];
    dir[0] = 0x80000000u;
    for (int k = 1; k < 32; ++k) dir[k] = dir[k - 1] ^ (dir[k - 1] >> 1);
    for (int b = 0; b < 4; ++b)
      for (int v = 0; v < 256; ++v) {
        uint32_t r = 0;
        for (int bit = 0; bit < 8; ++bit)
          if (v & (1 << bit)) r ^= dir[8 * b + bit];
        t[b][v] = reverseBits(r);
      }
  }
};
// The second Sobol dimension of point i, bits reversed.
inline uint32_t sobol1Reversed(uint32_t i) {
  static const Sobol1Tables tables;  // immutable after construction (thread-safe static init)
  return tables.t[0][i & 255] ^ tables.t[1][(i >> 8) & 255] ^ tables.t[2][(i >> 16) & 255] ^ tables.t[3][i >> 24];
}
}  // namespace sobol_detail

class PixelSampler {
 public:
  PixelSampler() = default;
  PixelSampler(uint64_t seed, uint32_t pixelIndex, uint32_t sampleIndex)
      : key_(sobol_detail::hash32(static_cast<uint32_t>(seed ^ (seed >> 32)), pixelIndex)), sampleReversed_(sobol_detail::reverseBits(sampleIndex)) {}
  // The next 2D point of this sample's path (dimension pair k = call number).
  Vec2d next2D() { return nextPoint(true); }
  // The first coordinate of next2D() (the pair is used up; its second coordinate is not computed).
  double next1D() { return nextPoint(false).x(); }

 private:
  Vec2d nextPoint(bool withY) {
    using namespace sobol_detail;
    // One 64-bit hash per dimension pair gives the shuffle seed and the two scramble seeds.
    const uint64_t h = mix64((uint64_t(key_) << 32) | pair_++);
    const uint32_t shuffleSeed = static_cast<uint32_t>(h), seedX = static_cast<uint32_t>(h >> 32);
    // owenScramble(x, s) = reverseBits(laineKarras(reverseBits(x), s)), with the reversals
    // that cancel left out.
    const uint32_t index = reverseBits(laineKarras(sampleReversed_, shuffleSeed));  // shuffled order per pair
    const uint32_t x = reverseBits(laineKarras(index, seedX));                      // owenScramble(reverseBits(index))
    constexpr double s = 1.0 / 4294967296.0;
    if (!withY) return {x * s, 0.0};
    const uint32_t seedY = static_cast<uint32_t>((h * 0x9e3779b97f4a7c15ull) >> 32);
    const uint32_t y = reverseBits(laineKarras(sobol1Reversed(index), seedY));  // owenScramble(sobol dimension 2 of index)
    return {x * s, y * s};
  }

  uint32_t key_ = 0;
  uint32_t sampleReversed_ = 0;  // the sample index, bits reversed
  uint32_t pair_ = 0;
};

}  // namespace binsynth
