#pragma once

// Analytic test problems shared by the optimiser's tests, driver and benchmark.

#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "tools/optimize/batch_evaluator.h"
#include "tools/optimize/optimizer_config.h"
#include "tools/optimize/rng.h"

namespace naowalk::optimize::testing {

// Minimum of the shifted sphere: c_i = 0.5 + 0.375 i - (i odd ? 2 : 0), all inside [-5, 5].
inline double SphereCentre(size_t i) { return 0.5 + 0.375 * static_cast<double>(i) - (i % 2 ? 2.0 : 0.0); }

// f(x) = sum_i (x_i - c_i)^2, minimum 0 at x = c.
inline double ShiftedSphere(const std::vector<double>& x) {
  double f = 0.0;
  for (size_t i = 0; i < x.size(); ++i) f += (x[i] - SphereCentre(i)) * (x[i] - SphereCentre(i));
  return f;
}

// Rosenbrock, minimum 0 at x = (1, ..., 1).
inline double Rosenbrock(const std::vector<double>& x) {
  double f = 0.0;
  for (size_t i = 0; i + 1 < x.size(); ++i)
    f += 100.0 * (x[i + 1] - x[i] * x[i]) * (x[i + 1] - x[i] * x[i]) + (1.0 - x[i]) * (1.0 - x[i]);
  return f;
}

// Noise drawn from the evaluation seed only, so results test the seed plumbing.
inline double SeedNoise(uint64_t seed) {
  Rng rng(seed);
  return rng.Normal();
}

// Shifted sphere plus noise_sigma * N(0,1) from the seed; metrics = {clean f, noise}.
// sleep_ms > 0 sleeps per call so a run can be killed mid-generation.
inline Evaluator NoisySphere(double noise_sigma, int sleep_ms = 0) {
  return [noise_sigma, sleep_ms](const std::vector<double>& x, uint64_t seed) {
    if (sleep_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(sleep_ms));
    const double clean = ShiftedSphere(x);
    const double noise = noise_sigma * SeedNoise(seed);
    return EvaluationResult{clean + noise, {clean, noise}};
  };
}

// Bounds [-5, 5] named p0..p{n-1}.
inline std::vector<ParameterBound> BoxBounds(int n) {
  std::vector<ParameterBound> bounds;
  for (int i = 0; i < n; ++i) bounds.push_back({"p" + std::to_string(i), -5.0, 5.0});
  return bounds;
}

}  // namespace naowalk::optimize::testing
