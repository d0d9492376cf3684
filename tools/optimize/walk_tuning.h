// The walk-tuning problem that "naowalk optimize" solves, as a library for any caller of the
// optimiser (C++ now, the Python module later): a genome is a vector of walk parameters, each
// candidate walks a scenario closed loop on the simulated Nao, and its fitness is the paper's
// f = -|dX| + |dY| + 100 fell (loop::RunSummary::fitness; lower is better).
//
//   tuning::WalkProblem problem{model, world, scenario, base_params, tuning::GeneNames(config), seconds};
//   optimize::ThreadPoolBatchEvaluator evaluator(tuning::MakeWalkEvaluatorFactory(problem), threads);
//   optimize::Optimizer(config, evaluator).Run(options);
//
// Evaluations are deterministic: the same genome and evaluation seed give the same result,
// bit for bit, on any evaluator, thread or MPI rank. The optimiser itself (tools/optimize,
// naowalk_optimize) knows nothing of walk/ or sim/; this target (naowalk_walk_tuning) joins it
// to the closed loop (naowalk_loop).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/robot_model.h"
#include "sim/world_config.h"
#include "tools/loop/closed_loop.h"
#include "tools/loop/mlp_policy.h"
#include "tools/loop/scenario.h"
#include "tools/optimize/batch_evaluator.h"
#include "tools/optimize/optimizer_config.h"
#include "walk/walk_params.h"

namespace naowalk::tuning {

// Fitness of a candidate whose parameters fail WalkParams::Validate() (or that the controller
// refuses): worse than any fall (a fall scores at most 100 plus a few metres), so the
// optimiser drops it. Its metrics are all zero: the robot never ran.
inline constexpr double kInvalidFitness = 1000.0;

// The names of optimize::EvaluationResult::metrics, in order: torso displacement along x and y
// (m), 1 if the robot fell else 0, mean forward speed until the end or the fall (m/s).
// history.csv holds best.<name>, median.<name> and mean.<name> of each per generation.
const std::vector<std::string>& MetricNames();
// The index of each of them in the metrics.
enum WalkMetric : size_t { kMetricDistanceX, kMetricDeviationY, kMetricFell, kMetricSpeedX, kWalkMetricCount };

// The continuous WalkParams fields, the names a gene (a ga.yaml bound) may take; the integer
// robot_type cannot be a gene.
std::vector<std::string> GenomeNames();

// The gene names of an optimiser configuration: its bounds' names, in order.
std::vector<std::string> GeneNames(const optimize::OptimizerConfig& config);

// Throws std::runtime_error "<where>: bounds[i] (<name>): expected min/max in [lo, hi] <unit>
// (the walk parameter's range), got [min, max]" for a bound reaching outside its field's own
// range, where every candidate near it would be invalid.
void CheckBoundsInsideFields(const optimize::OptimizerConfig& config, const std::string& where);

// `base` with gene i written to the field gene_names[i] (walk::SetParamByName). The result is
// not validated. Throws std::invalid_argument if the lengths differ.
walk::WalkParams WithGenome(walk::WalkParams base, const std::vector<std::string>& gene_names,
                            const std::vector<double>& genome);

// What every candidate runs. Noise, if any, is already applied to `world` and `scenario`
// (loop::ApplyNoise), so only the evaluation seed varies between repetitions.
struct WalkProblem {
  std::shared_ptr<const sim::RobotModel> model;  // shared, read-only, by every evaluator
  sim::WorldConfig world;
  loop::Scenario scenario;
  walk::WalkParams base_params;
  std::vector<std::string> gene_names;
  double seconds = 0.0;  // simulated time per evaluation (s); a fall ends it earlier
  // The controller that walks each candidate's parameters, by name (loop::MakeController).
  std::string controller = "paper";
  // A learned residual on that controller (loop::MakeController's policy), or none.
  std::shared_ptr<const loop::MlpPolicy> policy;
};

// Walks one genome on `closed_loop` (a world built for problem.model and problem.world) with
// every random draw seeded by evaluation_seed, stopping at a fall: the run's summary, or
// nullopt for a parameter set the walk cannot use (walk::InvalidWalkParams, from
// WalkParams::Validate() or the engine). Every other error propagates: a genome of the wrong
// length (std::invalid_argument), an unknown controller, a policy that does not fit the robot,
// out of memory; they are faults of the run, not of the candidate.
std::optional<loop::RunSummary> WalkGenome(const WalkProblem& problem, loop::ClosedLoop& closed_loop,
                                           const std::vector<double>& genome, uint64_t evaluation_seed);

// Evaluates one genome on `closed_loop` (a world built for problem.model and problem.world),
// seeding every random draw with evaluation_seed: fitness and the metrics of MetricNames(),
// or kInvalidFitness and zero metrics for an invalid parameter set. Does not throw for bad
// parameters (a failing simulation is a status the fitness already counts); throws what
// WalkGenome throws.
optimize::EvaluationResult EvaluateWalk(const WalkProblem& problem, loop::ClosedLoop& closed_loop,
                                        const std::vector<double>& genome, uint64_t evaluation_seed);

// The optimiser's evaluator factory: each evaluator it makes owns a ClosedLoop (its world) and
// calls EvaluateWalk. The problem is copied and shared by all of them.
optimize::EvaluatorFactory MakeWalkEvaluatorFactory(const WalkProblem& problem);

}  // namespace naowalk::tuning
