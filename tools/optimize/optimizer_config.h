#pragma once

// Configuration of a naowalk optimisation run and its strict YAML loader (ga.yaml).

#include <cstdint>
#include <string>
#include <vector>

#include "sim/config_error.h"

namespace naowalk::optimize {

enum class Algorithm { kGa, kCmaEs };

// Search interval of one parameter, in the parameter's own unit (m, rad, s, ...).
// min == max is allowed and pins the parameter.
struct ParameterBound {
  std::string name;
  double min = 0.0;
  double max = 0.0;
};

// CMA-ES's uncertainty handling (UH-CMA-ES: Hansen, Niederberger, Guzzella, Koumoutsakos,
// "A Method for Handling Uncertainty in Evolutionary Optimization...", IEEE TEC 2009). Each
// generation about reevaluation_rate * lambda candidates are measured a second time with fresh
// seeds; the rank changes this causes, beyond what chance among equals gives, measure whether
// the noise dominates the ranking (s > 0). If the smoothed measure is > 0 the evaluations per
// candidate grow by evaluation_factor (up to max_evaluations_per_candidate) and sigma by
// sigma_factor; otherwise the evaluations shrink by evaluation_factor^(1/4) down to
// evaluations_per_candidate. A candidate's fitness is the mean of all its evaluations.
struct CmaNoiseHandling {
  bool enabled = false;
  double reevaluation_rate = 0.3;  // r_lambda; safe 0.1..0.5
  double theta = 0.2;              // percentile of the limit rank change, theta * 50
  double cumulation = 0.3;         // c_s, smoothing of s; 1 = none
  double sigma_factor = 0.0;       // alpha_sigma; 0 = 1 + 2 / (n + 10)
  double evaluation_factor = 1.5;  // alpha_t
  int max_evaluations_per_candidate = 30;
};

// Everything that determines a run. Defaults match the YAML defaults documented in
// LoadOptimizerConfig. All fractions are fractions of a parameter's range (max - min).
struct OptimizerConfig {
  Algorithm algorithm = Algorithm::kGa;
  // Candidates per generation (GA population, CMA-ES lambda). More: broader search, slower
  // generations. Safe range 8..200.
  int population = 40;
  // Generations to run, counting the initial one; a run does at most
  // population * generations * evaluations_per_candidate evaluator calls.
  int generations = 300;
  // Seed of the optimiser's generator and of every evaluation seed.
  uint64_t seed = 1;
  // Worker threads of the default batch evaluator; 0 = std::thread::hardware_concurrency().
  // Does not change results.
  int threads = 0;

  // GA: best candidates copied unchanged (and not re-evaluated) into the next generation.
  // More: faster convergence, less diversity. Safe range 1..population/5.
  int elite_count = 2;
  // GA: evaluate the elites again each generation with fresh noise seeds instead of keeping
  // their old fitness (the paper keeps it), so that a lucky draw does not survive and
  // robustness is selected. Costs elite_count x evaluations_per_candidate walks a generation.
  bool reevaluate_elites = false;
  // GA: candidates drawn (with replacement) per tournament. More: stronger selection
  // pressure. Safe range 2..5.
  int tournament_size = 3;
  // GA: probability that a selected pair is recombined rather than copied. Safe 0.6..1.
  double crossover_rate = 0.9;
  // GA: alpha of BLX-alpha blend crossover: each child gene is uniform in
  // [lo - alpha d, hi + alpha d], d = hi - lo of the parents. 0.5 keeps the spread of the
  // population on average; more explores, less contracts. Safe range 0..1.
  double blend_alpha = 0.5;
  // GA: per-gene probability of Gaussian mutation. Safe 1/n..0.5.
  double mutation_rate = 0.2;
  // GA: standard deviation of the mutation step, as a fraction of the range. Safe 0.01..0.3.
  double mutation_sigma_fraction = 0.1;

  // CMA-ES: initial step size sigma_0 in normalised coordinates (fraction of the range).
  // Safe range 0.1..0.5; about a quarter of the distance to the optimum is ideal.
  double initial_sigma_fraction = 0.3;
  CmaNoiseHandling cma_noise;

  // Evaluations of each candidate with different evaluation seeds; its fitness is the
  // mean. The paper uses 3. More: less noise, proportionally slower.
  int evaluations_per_candidate = 3;
  // Evaluator calls after which the run stops (at the end of the generation that reaches
  // them); 0 = none, generations alone decide. For comparing algorithms on one budget. Like
  // `generations` it may change on resume.
  int64_t evaluation_budget = 0;

  // One bound per genome entry, in genome order. Required, non-empty, unique names.
  std::vector<ParameterBound> bounds;
  // Optional, empty or one value per bound inside the bound: the GA seeds its first
  // population around it (candidate 0 is the guess itself), CMA-ES starts its mean there.
  std::vector<double> initial_guess;
};

// Checks the invariants LoadOptimizerConfig enforces, for configurations built in code or
// changed after loading (naowalk optimize's command-line overrides): the same ranges, written
// once, so a value out of range is reported as the same value in a file would be. `where`
// prefixes the message. Throws sim::ConfigError (a std::runtime_error)
// "<where>: <key path>: expected <what>, got <what>", a value quoted as a file's would be
// (got "0.5").
void ValidateOptimizerConfig(const OptimizerConfig& config, const std::vector<std::string>& allowed_parameter_names,
                             const std::string& where = "optimizer config");

// Loads ga.yaml. Schema (every key optional except bounds; defaults as in OptimizerConfig):
//   algorithm: ga | cma_es
//   population: int in [2, 1000000]     generations: int in [1, 100000000]
//   seed: unsigned 64-bit int           threads: int in [0, 1024]
//   evaluations_per_candidate: int in [1, 1000]
//   evaluation_budget: int in [0, 2^53]
//   ga:     {elite_count: int in [0, population-1], reevaluate_elites: bool,
//            tournament_size: int in [1, population],
//            crossover_rate: [0,1], blend_alpha: [0,2], mutation_rate: [0,1],
//            mutation_sigma_fraction: (0,1]}
//   cma_es: {initial_sigma_fraction: (0,1],
//            noise_handling: {reevaluation_rate: (0,1], theta: (0,2], cumulation: (0,1],
//                             sigma_factor: 0 or [1,2], evaluation_factor: [1,4],
//                             max_evaluations_per_candidate: int in
//                                 [evaluations_per_candidate, 1000]}}
//           (noise_handling present = enabled; its keys default as in CmaNoiseHandling)
//   bounds: sequence of {name: string, min: number, max: number, initial: number (optional;
//           all or none)}
// Names must be unique and, if allowed_parameter_names is non-empty, belong to it. The file is
// read and parsed once. Throws sim::ConfigError (a std::runtime_error) with one line
// "<file>: <key path>: expected <what>, got <what>" on an unreadable file, bad YAML, unknown
// key, wrong type or out-of-range value.
OptimizerConfig LoadOptimizerConfig(const std::string& yaml_path,
                                    const std::vector<std::string>& allowed_parameter_names);

// The same, from YAML text; `where` stands for the file name in messages.
OptimizerConfig ParseOptimizerConfig(const std::string& yaml_text, const std::string& where,
                                     const std::vector<std::string>& allowed_parameter_names);

// The effective configuration as YAML that ParseOptimizerConfig reads back to an equal
// config (doubles written with 17 significant digits).
std::string ToYaml(const OptimizerConfig& config);

// 64-bit FNV-1a hash of ToYaml(config) with `threads`, `generations` and
// `evaluation_budget` left out: none of them
// changes the trajectory, so a run may be resumed with another thread count or extended.
uint64_t ConfigFingerprint(const OptimizerConfig& config);

// "ga" or "cma_es".
std::string AlgorithmName(Algorithm algorithm);

}  // namespace naowalk::optimize
