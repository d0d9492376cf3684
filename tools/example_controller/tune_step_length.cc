// The optimiser from an installed naowalk: CMA-ES tunes the paper engine's step length and
// single-support time for a short forward walk, through the walk-tuning library
// (tools/optimize/walk_tuning.h), in a few dozen walks. Prints each generation and the best.
#include <cstdio>
#include <memory>

#include "tools/loop/walk_params_file.h"
#include "tools/optimize/optimizer.h"
#include "tools/optimize/walk_tuning.h"

using namespace naowalk;

int main() {
  const std::string data = NAOWALK_DATA_DIR;
  tuning::WalkProblem problem;
  problem.model = std::make_shared<const sim::RobotModel>(sim::LoadRobotModel(data + "/models/nao_type0.urdf"));
  problem.scenario = loop::LoadScenario(data + "/configs/scenarios/forward.yaml");
  problem.base_params = loop::LoadWalkParams(data + "/configs/walk_forward.yaml");
  problem.seconds = 3.0;

  optimize::OptimizerConfig config;
  config.algorithm = optimize::Algorithm::kCmaEs;
  config.population = 6;
  config.generations = 4;
  config.evaluations_per_candidate = 1;
  config.initial_sigma_fraction = 0.2;
  config.bounds = {{"step_x_m", 0.04, 0.11}, {"t_ss_s", 0.12, 0.3}};
  config.initial_guess = {problem.base_params.step_x_m, problem.base_params.t_ss_s};
  problem.gene_names = tuning::GeneNames(config);

  optimize::ThreadPoolBatchEvaluator evaluator(tuning::MakeWalkEvaluatorFactory(problem), 2);
  optimize::RunOptions options;
  options.on_generation = [](const optimize::GenerationReport& r) {
    std::printf("generation %d: best %.4f (step_x_m %.4f, t_ss_s %.4f)\n", r.generation, r.best, r.best_genome[0],
                r.best_genome[1]);
  };
  const optimize::RunResult result = optimize::Optimizer(config, evaluator).Run(options);
  std::printf("best fitness %.4f after %lld walks: step_x_m %.4f, t_ss_s %.4f\n", result.best_fitness,
              static_cast<long long>(result.evaluations), result.best_genome[0], result.best_genome[1]);
  return result.best_fitness < 0.0 ? 0 : 1;  // a walk forward has negative fitness
}
