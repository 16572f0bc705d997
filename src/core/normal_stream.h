#pragma once
// Standard normal values from an Rng, fast: Marsaglia and Tsang's ziggurat (2000) with 128
// layers. One 32-bit draw, a table look-up and a multiply give 98.8 % of the values; the rest
// take the exact fallback (wedges under the curve, the tail beyond r = 3.4426). The layer index
// takes the low 7 bits and the value the other 25, so the two never share bits (Doornik 2005
// found the original's shared bits correlated). For per-pixel noise; deterministic per stream.
#include <cstdint>

#include "core/rng.h"

namespace binsynth {

class NormalStream {
 public:
  explicit NormalStream(Rng& rng) : rng_(rng) {}
  double next();
  // Uniform in (0, 1) from 32 bits: plenty for noise.
  double uniform() { return (rng_.nextU32() + 0.5) * (1.0 / 4294967296.0); }

 private:
  Rng& rng_;
};

}  // namespace binsynth
