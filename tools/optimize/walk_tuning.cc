#include "tools/optimize/walk_tuning.h"

#include <stdexcept>

#include "tools/common/summary.h"
#include "tools/loop/controller_registry.h"
#include "tools/loop/walk_params_file.h"

namespace naowalk::tuning {

const std::vector<std::string>& MetricNames() {
  static const std::vector<std::string> names = {"distance_x_m", "deviation_y_m", "fell", "speed_x_mps"};
  return names;
}

std::vector<std::string> GenomeNames() {
  std::vector<std::string> names;
  for (const walk::ParamField& f : walk::WalkParamFields())
    if (f.member) names.push_back(f.name);
  return names;
}

std::vector<std::string> GeneNames(const optimize::OptimizerConfig& config) {
  std::vector<std::string> names;
  for (const auto& b : config.bounds) names.push_back(b.name);
  return names;
}

void CheckBoundsInsideFields(const optimize::OptimizerConfig& c, const std::string& where) {
  for (size_t i = 0; i < c.bounds.size(); ++i) {
    const auto& b = c.bounds[i];
    for (const walk::ParamField& f : walk::WalkParamFields()) {
      if (b.name != f.name) continue;
      if (b.min < f.min || b.max > f.max)
        throw std::runtime_error(where + ": bounds[" + std::to_string(i) + "] (" + b.name + "): expected min/max in [" +
                                 common::FormatDouble(f.min) + ", " + common::FormatDouble(f.max) + "] " + f.unit +
                                 " (the walk parameter's range), got [" + common::FormatDouble(b.min) + ", " +
                                 common::FormatDouble(b.max) + "]");
    }
  }
}

walk::WalkParams WithGenome(walk::WalkParams params, const std::vector<std::string>& gene_names,
                            const std::vector<double>& genome) {
  if (genome.size() != gene_names.size())
    throw std::invalid_argument("tuning::WithGenome: expected " + std::to_string(gene_names.size()) + " genes, got " +
                                std::to_string(genome.size()));
  for (size_t i = 0; i < gene_names.size(); ++i) walk::SetParamByName(params, gene_names[i], genome[i]);
  return params;
}

std::optional<loop::RunSummary> WalkGenome(const WalkProblem& problem, loop::ClosedLoop& closed_loop,
                                           const std::vector<double>& genome, uint64_t evaluation_seed) {
  // A controller per candidate: its constructor validates the parameters too.
  const walk::WalkParams params = WithGenome(problem.base_params, problem.gene_names, genome);
  std::unique_ptr<loop::Controller> controller;
  try {
    params.Validate();
    controller = loop::MakeController(problem.controller, *problem.model, params, problem.policy);
  } catch (const walk::InvalidWalkParams&) {  // only this means "invalid genome"
    return std::nullopt;
  }
  loop::RunOptions options;
  options.seed = evaluation_seed;
  options.seconds = problem.seconds;
  options.stop_on_fall = true;
  return closed_loop.Run(loop::ResolveParamsSteps(problem.scenario, params), *controller, options);
}

optimize::EvaluationResult EvaluateWalk(const WalkProblem& problem, loop::ClosedLoop& closed_loop,
                                        const std::vector<double>& genome, uint64_t evaluation_seed) {
  const std::optional<loop::RunSummary> r = WalkGenome(problem, closed_loop, genome, evaluation_seed);
  std::vector<double> metrics(kWalkMetricCount, 0.0);
  if (!r) return optimize::EvaluationResult{kInvalidFitness, metrics};
  metrics[kMetricDistanceX] = r->distance_x_m;
  metrics[kMetricDeviationY] = r->deviation_y_m;
  metrics[kMetricFell] = r->fell ? 1.0 : 0.0;
  metrics[kMetricSpeedX] = r->mean_speed_x_mps;
  return optimize::EvaluationResult{r->fitness, metrics};
}

optimize::EvaluatorFactory MakeWalkEvaluatorFactory(const WalkProblem& problem) {
  auto shared = std::make_shared<const WalkProblem>(problem);
  return [shared]() -> optimize::Evaluator {
    auto closed_loop = std::make_shared<loop::ClosedLoop>(shared->model, shared->world);
    return [shared, closed_loop](const std::vector<double>& genome, uint64_t evaluation_seed) {
      return EvaluateWalk(*shared, *closed_loop, genome, evaluation_seed);
    };
  };
}

}  // namespace naowalk::tuning
