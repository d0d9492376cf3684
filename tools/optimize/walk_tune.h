// One tuning run of a scenario's walk, start to finish (naowalk tune): what the
// hand-run pipeline (docs/tuning_history.md) did with naowalk optimize, tools/scripts/pick_robust_genome.py
// and tools/scripts/validate_walk.sh.
//
//   1. Search: CMA-ES (or the given optimiser config) on the walk-tuning problem
//      (walk_tuning.h), from the start parameters, into DIR/search (history.csv, checkpoint.bin,
//      config.yaml: the files of naowalk optimize, so --resume continues it byte for byte).
//   2. Pick: the best candidate of every k-th generation, counting back from the last (at most
//      pick_candidates of them), walks the selection seeds; the one with the fewest falls, then
//      the highest mean progress rate, then the latest generation, is chosen.
//   3. Validation: the chosen set walks the validation seeds, as validate_walk.sh does.
//
// Seeds. The search draws its evaluation seeds from optimize::EvaluationSeed(seed, generation,
// candidate, repetition), a 64-bit hash; selection uses kFirstSelectionSeed .. +K-1 (3001..,
// as speed_map.sh's pick), validation kFirstValidationSeed .. +V-1 (1001.., as
// validate_walk.sh); K and V are at most kMaxSeeds, so the two ranges never meet. Every walk
// has the noise of the problem (configs/noise_ga.yaml by default) and the same simulated time.
//
// Budget. In walks (budget_walks): the pick (K x pick_candidates) and the validation (V) are
// reserved and the search gets the rest, stopping at the end of the last generation that fits,
// so the run never walks more than the budget, and the result does not depend on the thread
// count or on interruptions. In wall time (budget_s, counted over all sessions of the run): the
// search stops once its next generation plus the pick and validation, at the walks per second
// measured so far with kTimeHeadroom, would end after budget_s; the pick then takes as many
// candidates as the remaining time allows at that rate (at least one). The run does at least one
// generation, so a budget shorter than one generation plus pick and validation is exceeded.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tools/optimize/batch_evaluator.h"
#include "tools/optimize/optimizer_config.h"
#include "tools/optimize/walk_tuning.h"
#include "walk/walk_params.h"

namespace naowalk::tuning {

inline constexpr uint64_t kFirstSelectionSeed = 3001;
inline constexpr uint64_t kFirstValidationSeed = 1001;
inline constexpr int kMaxSeeds = 2000;
// Factor on the predicted time of what is left, under --budget-s: throughput varies by about
// 10 % on a shared machine; 1.2 keeps a run inside its budget without wasting much of it.
inline constexpr double kTimeHeadroom = 1.2;

// The search configuration naowalk tune uses for a shipped scenario: CMA-ES as in
// configs/cma_forward_plain.yaml (population, walks per candidate, sigma, seed), with the bounds
// of that file for `forward` and of configs/map/ga_<dir>.yaml for map-<dir> (map-turn-left:
// ga_turn_left.yaml); the right-hand directions (map-right, map-forward-right,
// map-back-right) take the left-hand file's bounds mirrored (step_y_m and step_theta_rad
// negated), as speed_map.sh mirrors their parameter sets. `*source` names the file(s) read.
// The bounds' initial values are dropped: the start parameters set them (WithStart). Throws
// std::invalid_argument "no default search config for scenario X (...): give --config" for
// any other scenario, sim::ConfigError for a bad file.
optimize::OptimizerConfig DefaultTuneConfig(const std::string& configs_dir, const std::string& scenario_name,
                                            std::string* source);

// `config` with initial_guess set to the start parameters' gene values, each clamped into
// its bound; returns the count of clamped genes in *clamped.
optimize::OptimizerConfig WithStart(optimize::OptimizerConfig config, const walk::WalkParams& start, int* clamped);

// Makes the evaluator of one stage from its factory: Tune() makes exactly two, in this order, the
// search's (MakeWalkEvaluatorFactory) and then the pick's and validation's (MakeSeedScoreFactory),
// so that MPI ranks other than 0 can serve the same two in turn. Empty: a thread pool.
using EvaluatorMaker = std::function<std::unique_ptr<optimize::BatchEvaluator>(optimize::EvaluatorFactory)>;

// The pick's and validation's evaluator: metrics fell (0/1), progress rate (m/s or rad/s along
// the objective), |deviation y| (m), at the indices of SeedMetric. An invalid set scores as a
// fall with no progress.
enum SeedMetric : size_t { kSeedFell, kSeedProgressRate, kSeedAbsDeviationY, kSeedMetricCount };
optimize::EvaluatorFactory MakeSeedScoreFactory(const WalkProblem& problem);

// The search's cumulative wall time per generation (s), from search/wall_times.csv
// ("generation,wall_s" and a row per generation); none if the file does not exist. A row that
// is not "G,SECONDS" throws std::runtime_error "<path>:<line>: wall_s: expected ..., got ...".
std::vector<double> ReadWallTimes(const std::string& path);
// The generation count a time budget stopped the search at (search/time_budget_stop.txt, one
// whole number); std::runtime_error "<path>:1: expected ..., got ..." otherwise.
int ReadStopGeneration(const std::string& path);

struct TuneSettings {
  WalkProblem problem;               // noise applied; base_params = the start parameters
  optimize::OptimizerConfig config;  // the search; its bounds are problem.gene_names
  int64_t budget_walks = 0;          // exactly one of budget_walks and budget_s is > 0
  double budget_s = 0.0;
  int selection_seeds = 10;       // K in [1, kMaxSeeds]
  int validation_seeds = 20;      // V in [1, kMaxSeeds]
  int pick_candidates = 8;        // at most this many generations' bests walk the selection seeds
  int threads = 1;                // evaluation threads; results do not depend on them
  EvaluatorMaker make_evaluator;  // MPI: results do not depend on the ranks either
  std::string out_dir;
  bool resume = false;
  std::string command;  // the command line, for walk.yaml's header
  // Written to out_dir/effective.yaml once the directory is accepted (empty: not written).
  std::string effective_yaml;
  // One line of progress (no newline), or none.
  std::function<void(const std::string&)> progress;
};

// Walks of one parameter set over consecutive seeds. Progress rate along the scenario's
// objective (loop::RunSummary::progress_rate: m/s, rad/s for a turn); an invalid set counts
// as a fall with progress 0.
struct SeedScore {
  int seeds = 0;
  int falls = 0;
  double mean_progress_rate = 0.0;
  double min_progress_rate = 0.0;
  double mean_abs_deviation_y_m = 0.0;
};

struct PickCandidate {
  int generation = 0;           // 0-based, as in search/history.csv
  int64_t walks = 0;            // search walks up to and including that generation
  double search_wall_s = -1.0;  // search wall time at that generation (all sessions), -1 unknown
  std::vector<double> genome;
  SeedScore selection;
};

struct TuneResult {
  walk::WalkParams params;  // the chosen set (start parameters with its genes)
  std::vector<double> genome;
  int picked_generation = 0;
  std::vector<PickCandidate> candidates;  // ascending generation
  SeedScore validation;
  // The start (the given parameters) on the same validation seeds, and whether it was returned:
  // the search's set must fall less, or as often and be faster, to replace it.
  SeedScore start_validation;
  bool returned_start = false;
  int generations = 0;
  int64_t search_walks = 0, pick_walks = 0, validation_walks = 0;
  double wall_time_s = 0.0;         // all sessions
  double search_wall_time_s = 0.0;  // all sessions
};

// Checks the settings and the budget before anything runs: std::invalid_argument with a
// one-line message naming the option (--budget-walks, --budget-s, --selection-seeds, ...),
// e.g. "--budget-walks: expected at least 118 walks (one generation of 96, 2 x 8 pick walks, 2
// validation walks), got 48".
void CheckTuneSettings(const TuneSettings& settings);

// Runs search, pick and validation and writes into out_dir: walk.yaml (the chosen set, headed
// by the command and the validated figures as comments), report.json, curve.csv (per pick
// candidate: generation, walks, wall_s, selection figures, best selected speed so far),
// effective.yaml, and the search's files in out_dir/search. Throws std::invalid_argument as
// CheckTuneSettings, std::runtime_error for an out_dir that holds a run (unless resume) or
// cannot be written, and rethrows evaluation failures (the search checkpoint stays valid).
TuneResult Tune(const TuneSettings& settings);

}  // namespace naowalk::tuning
