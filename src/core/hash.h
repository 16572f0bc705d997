#pragma once
// FNV-1a, 64 bits: a content fingerprint (cache keys, config hashes), not a cryptographic hash.
#include <cstddef>
#include <cstdint>
#include <string>

namespace binsynth {

inline uint64_t fnv1a64(const void* data, size_t n, uint64_t h = 0xcbf29ce484222325ull) {
  const auto* b = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ull;
  return h;
}
inline uint64_t fnv1a64(const std::string& s, uint64_t h = 0xcbf29ce484222325ull) { return fnv1a64(s.data(), s.size(), h); }

}  // namespace binsynth
