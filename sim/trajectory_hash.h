// naowalk's one fold of doubles into a 64-bit hash (FNV-style, then an xor-shift): the world's
// trajectory hash (World::trajectory_hash(), over every body's pose and velocity after each
// step), the model fingerprint of a saved state (WorldStateOrigin::model_hash) and the tests'
// hashes of sensor readings all use it. Bit-exact: equal hashes mean equal doubles, bit for
// bit (0.0 and -0.0 differ). Header-only, so that the step's inner loop inlines it.
#pragma once

#include <cstdint>
#include <cstring>

namespace naowalk::sim {

// Where every trajectory hash starts (after construction and after each Beam()).
inline constexpr uint64_t kTrajectoryHashSeed = 0xcbf29ce484222325ull;

// Folds the bits of `value` into `h`.
inline uint64_t HashBits(uint64_t h, double value) {
  uint64_t bits;
  std::memcpy(&bits, &value, sizeof(bits));
  h = (h ^ bits) * 0x100000001b3ull;
  return h ^ (h >> 29);
}

}  // namespace naowalk::sim
