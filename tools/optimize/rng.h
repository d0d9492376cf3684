#pragma once

// Portable random numbers for the optimiser. std:: distributions are not guaranteed to give
// the same numbers on every standard library, so only the engine (std::mt19937_64, whose
// output and textual state are fixed by the standard) comes from <random>; uniform and
// normal draws are built here from its raw 64-bit output.

#include <cstdint>
#include <random>
#include <string>

#include "sim/splitmix64.h"

namespace naowalk::optimize {

// The splitmix64 finaliser (sim/splitmix64.h).
using sim::SplitMix64;

// Seed of one evaluation, a pure function of (run seed, generation, candidate index,
// repetition) chained through SplitMix64, so it never depends on the worker or the thread
// count.
uint64_t EvaluationSeed(uint64_t run_seed, int generation, int candidate, int repetition);

// Seeded generator owned by the optimiser; the only source of its random draws.
class Rng {
 public:
  // The engine is seeded with SplitMix64(seed), so nearby seeds give unrelated streams.
  explicit Rng(uint64_t seed);

  // Raw 64 bits from std::mt19937_64.
  uint64_t NextU64();
  // Uniform in [0, 1) with 53 random bits.
  double Uniform01();
  // Uniform integer in [0, n), unbiased (rejection sampling); n must be > 0.
  uint64_t UniformInt(uint64_t n);
  // Standard normal N(0, 1) by Box-Muller (the cosine branch only, so no cached state).
  double Normal();

  // The engine state in the standard's textual representation.
  std::string SaveState() const;
  // Restores a state from SaveState(). Throws std::runtime_error if it does not parse.
  void LoadState(const std::string& state);

 private:
  std::mt19937_64 engine_;
};

}  // namespace naowalk::optimize
