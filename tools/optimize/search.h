#pragma once

// The optimiser's algorithms behind one ask/tell interface, apart from the run loop
// (optimizer.h) that evaluates, checkpoints and writes history:
//
//   auto search = MakeSearch(config, state, rng);
//   while (...) {
//     const GenerationRequest request = search->Ask();
//     ... evaluate request.evaluations[k] repetitions of each request.genomes[k] ...
//     search->Tell(results);  // results[k]: candidate k's evaluations, in repetition order
//   }
//
// The search keeps everything it needs between generations in the OptimizerState it borrows
// (population, fitness, CMA-ES state), so a checkpoint of that state resumes it exactly.

#include <memory>
#include <vector>

#include "tools/optimize/batch_evaluator.h"
#include "tools/optimize/checkpoint.h"
#include "tools/optimize/optimizer_config.h"
#include "tools/optimize/rng.h"

namespace naowalk::optimize {

// The candidates of one generation and how often each is to be evaluated now.
struct GenerationRequest {
  std::vector<std::vector<double>> genomes;  // parameter units
  // Evaluations wanted per candidate, each with its own evaluation seed. 0: the candidate
  // keeps a fitness it already has (a GA elite without re-evaluation).
  std::vector<int> evaluations;
};

class Search {
 public:
  virtual ~Search() = default;
  // Proposes the next generation (number state.generations_done).
  virtual GenerationRequest Ask() = 0;
  // Takes the last Ask's evaluations: results[k] holds candidate k's
  // request.evaluations[k] results in repetition order (empty where 0 were asked). Sets
  // state.population, state.fitness (the mean over the candidate's evaluations; a NaN
  // counts as +inf) and state.metrics (means), and updates the algorithm's own state.
  // Throws std::runtime_error if the results do not match the request.
  virtual void Tell(const std::vector<std::vector<EvaluationResult>>& results) = 0;
};

// The configured algorithm over `state` and `rng` (both borrowed; they must outlive it). A
// fresh state (generations_done 0) is initialised here.
std::unique_ptr<Search> MakeSearch(const OptimizerConfig& config, OptimizerState& state, Rng& rng);

// UH-CMA-ES's measure of how much the noise reorders a generation (Hansen, Niederberger,
// Guzzella, Koumoutsakos, IEEE TEC 13(1), 2009, eqs. (2)-(4)): `fitness` holds the lambda
// first measurements, `remeasured` new measurements of the first remeasured.size() of them.
// Positive: the ranking is dominated by noise. `theta` picks the percentile of the limit
// rank change (theta * 50).
double RankChangeNoise(const std::vector<double>& fitness, const std::vector<double>& remeasured, double theta);

}  // namespace naowalk::optimize
