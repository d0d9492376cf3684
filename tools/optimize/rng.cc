#include "tools/optimize/rng.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace naowalk::optimize {

uint64_t EvaluationSeed(uint64_t run_seed, int generation, int candidate, int repetition) {
  uint64_t h = SplitMix64(run_seed);
  h = SplitMix64(h ^ static_cast<uint64_t>(static_cast<uint32_t>(generation)));
  h = SplitMix64(h ^ static_cast<uint64_t>(static_cast<uint32_t>(candidate)));
  h = SplitMix64(h ^ static_cast<uint64_t>(static_cast<uint32_t>(repetition)));
  return h;
}

Rng::Rng(uint64_t seed) : engine_(SplitMix64(seed)) {}

uint64_t Rng::NextU64() { return engine_(); }

double Rng::Uniform01() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

uint64_t Rng::UniformInt(uint64_t n) {
  // Reject the top partial block so every residue is equally likely.
  const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  uint64_t x = NextU64();
  while (x >= limit) x = NextU64();
  return x % n;
}

double Rng::Normal() {
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  const double u1 = 1.0 - Uniform01();  // (0, 1], so log(u1) is finite
  const double u2 = Uniform01();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

std::string Rng::SaveState() const {
  std::ostringstream out;
  out << engine_;
  return out.str();
}

void Rng::LoadState(const std::string& state) {
  std::istringstream in(state);
  std::mt19937_64 engine;
  in >> engine;
  if (in.fail()) throw std::runtime_error("rng state: expected a std::mt19937_64 state, got garbage");
  engine_ = engine;
}

}  // namespace naowalk::optimize
