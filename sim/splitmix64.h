// SplitMix64 (Steele, Lea and Flood, 2014), naowalk's one seed mixer. Every seeded stream (the
// world's sensor noise, the beam noise, the optimiser's evaluation seeds, the environments'
// seed streams) starts from it, so the same seed gives the same numbers on every platform.
// Header-only, so the tools share it without linking sim/.
#pragma once

#include <cstdint>

namespace naowalk::sim {

inline constexpr uint64_t kSplitMix64Gamma = 0x9E3779B97F4A7C15ull;

// The finaliser: a bijective 64-bit mix of x + gamma.
constexpr uint64_t SplitMix64(uint64_t x) {
  x += kSplitMix64Gamma;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// The stream: the next value of the generator whose state is `state` (advanced by gamma).
inline uint64_t NextSplitMix64(uint64_t& state) {
  const uint64_t value = SplitMix64(state);
  state += kSplitMix64Gamma;
  return value;
}

// A uniform draw in [0, 1) from the stream: the top 53 bits of its next value, scaled exactly.
// The one uniform of the seeded streams (the beam noise, the push task's pushes).
inline double UniformFromSplitMix64(uint64_t& state) {
  return static_cast<double>(NextSplitMix64(state) >> 11) * 0x1.0p-53;
}

}  // namespace naowalk::sim
