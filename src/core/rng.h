#pragma once
// Deterministic random numbers. Every stream is keyed by (job seed, scene index, purpose), never
// by time, thread id or iteration order, so any piece of work can be regenerated on its own.
#include <cstdint>
#include <string_view>

namespace binsynth {

inline uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// FNV-1a of a purpose tag, so streams for "camera" and "lights" never collide.
inline uint64_t hashTag(std::string_view tag) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : tag) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

inline uint64_t deriveSeed(uint64_t jobSeed, uint64_t index, std::string_view purpose) {
  return splitmix64(splitmix64(splitmix64(jobSeed) ^ index) ^ hashTag(purpose));
}

// PCG32 (O'Neill): small state, good statistics, cheap to copy per work item.
class Rng {
 public:
  explicit Rng(uint64_t seed, uint64_t stream = 0x853c49e6748fea9bull) {
    inc_ = (stream << 1u) | 1u;
    nextU32();
    state_ += seed;
    nextU32();
  }
  uint32_t nextU32() {
    const uint64_t old = state_;
    state_ = old * 6364136223846793005ull + inc_;
    const uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    const uint32_t rot = static_cast<uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((-rot) & 31));
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() {
    const uint64_t hi = nextU32(), lo = nextU32();
    return static_cast<double>(((hi << 32) | lo) >> 11) * (1.0 / 9007199254740992.0);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [lo, hi] (inclusive), without modulo bias.
  int64_t uniformInt(int64_t lo, int64_t hi) {
    const uint64_t span = static_cast<uint64_t>(hi - lo) + 1;
    if (span == 0) return lo;
    const uint64_t limit = UINT64_MAX - UINT64_MAX % span;
    uint64_t x;
    do { x = (static_cast<uint64_t>(nextU32()) << 32) | nextU32(); } while (x >= limit);
    return lo + static_cast<int64_t>(x % span);
  }

 private:
  uint64_t state_ = 0;
  uint64_t inc_ = 0;
};

}  // namespace binsynth
