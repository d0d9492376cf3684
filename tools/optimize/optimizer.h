#pragma once

// naowalk's parameter optimiser: a real-coded genetic algorithm (the method of Kasaei, Lau,
// Pereira, RoboCup 2019, section "Result": GA over the 8 walk parameters, each candidate
// evaluated 3 times and the mean taken) and CMA-ES as an alternative. The fitness is a
// callback (see batch_evaluator.h); this library never touches the simulator.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tools/optimize/batch_evaluator.h"
#include "tools/optimize/checkpoint.h"
#include "tools/optimize/optimizer_config.h"

namespace naowalk::optimize {

// Progress after one generation.
struct GenerationReport {
  int generation = 0;  // 0-based
  // Mean fitness over repetitions: best, mean and worst of this generation's candidates.
  double best = 0.0;
  double mean = 0.0;
  double worst = 0.0;
  std::vector<double> best_genome;  // parameter units
  int64_t evaluations_done = 0;     // evaluator calls in the whole run, including resumed part
  double evals_per_second = 0.0;    // this session's throughput (wall clock)
  double eta_s = 0.0;               // estimated wall time to the last generation, s
};

struct RunOptions {
  // Directory for history.csv, checkpoint.bin and config.yaml; created if missing. Empty:
  // nothing is written (no checkpoints, no resume).
  std::string out_dir;
  // Continue from out_dir/checkpoint.bin. Without it, a directory that already holds a
  // checkpoint or history is refused.
  bool resume = false;
  // Called on the caller's thread after each generation's checkpoint is written.
  std::function<void(const GenerationReport&)> on_generation;
  // Names of the evaluator's metrics, one per metric in EvaluationResult::metrics order:
  // history.csv then has the columns best.<name>, median.<name> and mean.<name> of each
  // (see HistoryRow). Empty: no metric columns. Names are not part of the checkpoint's
  // fingerprint.
  std::vector<std::string> metric_names;
  // Called after on_generation; true ends the run after this generation, as if
  // config.generations were reached (a wall-time budget: naowalk tune --budget-s). The
  // checkpoint holds that generation, so a --resume continues from it.
  std::function<bool(const GenerationReport&)> stop_after;
};

struct RunResult {
  std::vector<double> best_genome;   // best candidate over all generations, parameter units
  double best_fitness = 0.0;         // its mean fitness
  std::vector<double> best_metrics;  // its mean metrics
  int64_t evaluations = 0;           // evaluator calls in the whole run
  double wall_time_s = 0.0;          // this session only
  int generations_done = 0;
  std::vector<HistoryRow> history;  // one row per generation, the resumed part included
};

// Runs one optimisation. Generation g evaluates its candidates with evaluation seeds
// EvaluationSeed(config.seed, g, candidate, repetition); a candidate's fitness is the mean of
// its evaluations_per_candidate repetitions summed in repetition order. Results depend only
// on the configuration (not on threads or on how often the run was interrupted and resumed).
//
// GA, per generation after the first (uniform in the bounds, or around initial_guess):
//   the elite_count best are copied (keeping their fitness); the rest are children of
//   tournament-selected parents, BLX-alpha crossover with probability crossover_rate,
//   per-gene Gaussian mutation (sigma = mutation_sigma_fraction * range) with probability
//   mutation_rate, reflected back into the bounds.
// CMA-ES: (mu/mu_w, lambda) with lambda = population, mu = lambda/2, in [0, 1]^n normalised
//   coordinates; samples outside [0,1]^n are redrawn up to 10 times, then clipped, and the
//   repaired sample enters the update (Hansen 2016, eqs. of "A.1 (mu/mu_w, lambda)-CMA-ES").
//   With cma_es.noise_handling, UH-CMA-ES (CmaNoiseHandling): the evaluations per candidate
//   adapt, and candidate k's repetitions run 0 .. evaluations-1 as above.
// The algorithms are ask/tell objects (search.h); this class is their run loop: batches,
// checkpoints, history. It stops after config.generations, or earlier once
// config.evaluation_budget evaluator calls are done.
class Optimizer {
 public:
  // Throws sim::ConfigError (a std::runtime_error) if the config is invalid (see
  // ValidateOptimizerConfig).
  // `evaluator` is borrowed and must outlive the optimizer.
  Optimizer(OptimizerConfig config, BatchEvaluator& evaluator);
  ~Optimizer();

  // Runs (or resumes) to config.generations. Throws std::runtime_error, before any
  // evaluation and without touching existing files, if out_dir cannot be created or written
  // ("<dir>: ..."), holds results but resume is false, or resume is true and the checkpoint
  // is missing, corrupt or "from another configuration (fingerprint X, expected Y)". Rethrows
  // evaluator failures (the last completed generation's checkpoint stays valid).
  RunResult Run(const RunOptions& options);

  const OptimizerConfig& config() const { return config_; }

 private:
  OptimizerConfig config_;
  BatchEvaluator& evaluator_;
};

// Header of history.csv: "generation,best,mean,worst,evaluations,<param names...>", then for
// each metric name "best.<name>", for each "median.<name>", for each "mean.<name>".
std::string HistoryCsvHeader(const OptimizerConfig& config, const std::vector<std::string>& metric_names = {});
// history.csv contents for the rows, numbers printed with %.17g; a row without metrics (from a
// version 1 checkpoint) has empty metric fields.
std::string HistoryCsv(const OptimizerConfig& config, const std::vector<HistoryRow>& rows,
                       const std::vector<std::string>& metric_names = {});

}  // namespace naowalk::optimize
