// naowalk optimize: tunes walk parameters of a scenario with the optimiser library
// (tools/optimize) on the walk-tuning problem (tools/optimize/walk_tuning.h): the genome is
// the parameters named in the ga.yaml bounds, each candidate runs the closed loop and scores
// the paper's fitness f = -|dX| + |dY| + 100 fell.
//
// MPI: in a build with NAOWALK_HAVE_MPI, `--mpi` (or running under mpirun with more than one
// rank, detected from OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_SIZE) splits every batch over the
// ranks with MpiBatchEvaluator. Rank 0 runs the optimiser and writes every file; the other
// ranks evaluate, print nothing and exit 0. The results equal a threaded run's. Without
// NAOWALK_HAVE_MPI, --mpi or an mpirun of several ranks is a usage error (exit 2).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "sim/strict_yaml.h"
#include "tools/cli/commands.h"
#include "tools/common/atomic_file.h"
#include "tools/common/progress.h"
#include "tools/common/summary.h"
#include "tools/loop/noise_file.h"
#include "tools/loop/walk_params_file.h"
#include "tools/optimize/batch_evaluator.h"
#include "tools/optimize/optimizer.h"
#include "tools/optimize/optimizer_config.h"
#include "tools/optimize/walk_tuning.h"
#ifdef NAOWALK_HAVE_MPI
#include "tools/optimize/mpi_batch_evaluator.h"
#endif

namespace naowalk::cli {

CommandLine OptimizeCommandLine() {
  CommandLine c("optimize", "--scenario NAME --out DIR [options]",
                "Tunes a scenario's walk parameters with a GA or CMA-ES, writing the results to DIR.");
  c.AddText("scenario", "NAME", "a scenario name or file, as for naowalk walk")
      .Required("a scenario name (forward, omni, ...)")
      .AddText("out", "DIR", "output directory (refused if it holds results, unless --resume)")
      .Required("an output directory")
      .AddText("config", "F", "optimiser YAML (default configs/ga_forward.yaml)")
      .AddInteger("generations", "G", "override the config's generations", 1, 1000000)
      .AddInteger("population", "P", "override the config's population", 2, 100000)
      .AddInteger("threads", "T", "evaluation threads, 0 = all cores (results do not depend on it)", 0, 1024)
      .AddInteger("seed", "S", "override the config's seed", 0, 1LL << 62)
      .AddText("params", "F", "base walk parameters YAML (default: the scenario's)")
      .AddText("noise", "F", "noise of every evaluation (default configs/noise_ga.yaml)")
      .AddNumber("seconds", "S", "simulated time per evaluation in s (default: the scenario's)", 0.02, 3600.0);
  AddControllerOption(c);
  AddTimingOption(c);
  c.AddFlag("resume", "continue the run in DIR from its checkpoint")
      .AddFlag("mpi", "split every generation over MPI ranks (builds with MPI)")
      .AddFlag("quiet", "no per-generation progress on standard error");
  return c;
}

int RunOptimize(const CommandLine& a, [[maybe_unused]] int argc, [[maybe_unused]] char** argv) {
  const std::string out_dir = a.String("out", "");
  const bool resume = a.Flag("resume");
  const bool quiet = a.Flag("quiet");

  // Optimiser configuration: the file, then the command-line overrides.
  const std::string configs = DataPath("configs");
  const std::string config_path = ConfigOption(a, "config", configs + "/ga_forward.yaml");
  const std::vector<std::string> genome_names = tuning::GenomeNames();
  optimize::OptimizerConfig config = optimize::LoadOptimizerConfig(config_path, genome_names);
  tuning::CheckBoundsInsideFields(config, config_path);
  if (a.Has("population")) config.population = static_cast<int>(a.Integer("population", 0));
  if (a.Has("generations")) config.generations = static_cast<int>(a.Integer("generations", 0));
  if (a.Has("threads")) config.threads = static_cast<int>(a.Integer("threads", 0));
  if (a.Has("seed")) config.seed = static_cast<uint64_t>(a.Integer("seed", 0));
  try {
    optimize::ValidateOptimizerConfig(config, genome_names, config_path + " with command-line overrides");
  } catch (const std::runtime_error& e) {
    throw common::UsageError(std::string("optimize: ") + e.what());
  }
  const int threads =
      config.threads > 0 ? config.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  // The experiment: scenario, base parameters, noise (applied as `naowalk walk --noise`).
  const loop::Scenario scenario = loop::LoadScenario(loop::ScenarioPath(configs, a.String("scenario", "")));
  const std::string params_path = a.Has("params") ? ConfigOption(a, "params") : loop::ParamsPath(scenario, configs);
  const walk::WalkParams base_params = loop::LoadWalkParams(params_path);
  const std::string noise_path = ConfigOption(a, "noise", configs + "/noise_ga.yaml");
  const loop::NoiseConfig noise = loop::LoadNoiseConfig(noise_path);
  sim::WorldConfig world_config;
  ApplyTimingOption(a, world_config);
  loop::Scenario run_scenario = scenario;
  loop::ApplyNoise(noise, world_config, run_scenario);
  const double seconds = a.Number("seconds", scenario.seconds);

  const bool use_mpi = a.Flag("mpi") || UnderMpiRun();
#ifndef NAOWALK_HAVE_MPI
  // Every rank would otherwise run the whole optimisation into the same directory.
  if (use_mpi) a.Fail("mpi", "a naowalk built with -DNAOWALK_WITH_MPI=ON for --mpi or mpirun", "a build without MPI");
#endif

  // The walk-tuning problem (tools/optimize/walk_tuning.h): one const model shared by all
  // workers; each worker owns its world and builds a controller per candidate.
  tuning::WalkProblem problem;
  problem.model =
      std::make_shared<const sim::RobotModel>(sim::LoadRobotModel(DefaultModelPath(base_params.robot_type)));
  problem.world = world_config;
  problem.scenario = run_scenario;
  problem.base_params = base_params;
  problem.gene_names = tuning::GeneNames(config);
  problem.seconds = seconds;
  problem.controller = a.String("controller", "paper");
  problem.policy = PolicyOption(a);
  ControllerOption(a, *problem.model, base_params);  // a controller that refuses the start set fails here, not silently
  const std::optional<loop::PolicyRecord> policy = loop::RecordPolicy(problem.policy.get());
  const optimize::EvaluatorFactory factory = tuning::MakeWalkEvaluatorFactory(problem);

  // The MPI session is declared first so that it finalises after the evaluator is gone.
#ifdef NAOWALK_HAVE_MPI
  std::unique_ptr<optimize::MpiSession> mpi_session;
#endif
  std::unique_ptr<optimize::BatchEvaluator> evaluator;
#ifdef NAOWALK_HAVE_MPI
  if (use_mpi) {
    mpi_session = std::make_unique<optimize::MpiSession>(&argc, &argv);
    auto mpi = std::make_unique<optimize::MpiBatchEvaluator>(factory, config.threads);
    if (!mpi->is_root()) {
      mpi->ServeUntilStopped();
      return 0;
    }
    evaluator = std::move(mpi);
  }
#endif
  if (!evaluator) evaluator = std::make_unique<optimize::ThreadPoolBatchEvaluator>(factory, threads);

  // effective.yaml is written once the optimiser has accepted the directory (after the first
  // generation's checkpoint), so a refused run leaves the directory as it was.
  bool effective_written = false;
  auto write_effective = [&]() {
    if (effective_written) return;
    sim::YamlWriter w;
    w.Key("scenario", scenario.name)
        .Key("scenario_seconds", seconds)
        .Key("ga_config", config_path)
        .Key("params_file", params_path)
        .Key("noise_file", noise_path)
        .Key("seed", static_cast<unsigned long long>(config.seed))
        .Key("controller", problem.controller);
    AddPolicyKeys(policy, w);
    w.Document("base_params", loop::WalkParamsToYaml(base_params))
        .Document("world", sim::WorldConfigToYaml(world_config))
        .Document("noise", loop::NoiseConfigToYaml(noise));
    common::WriteFileAtomically(
        out_dir + "/effective.yaml",
        "# effective configuration of this naowalk optimize run (optimiser: config.yaml)\n" + w.Finish());
    effective_written = true;
  };

  optimize::Optimizer optimizer(config, *evaluator);
  optimize::RunOptions run_options;
  run_options.out_dir = out_dir;
  run_options.resume = resume;
  run_options.metric_names = tuning::MetricNames();
  double last_evals_per_second = 0.0;
  run_options.on_generation = [&](const optimize::GenerationReport& g) {
    write_effective();
    last_evals_per_second = g.evals_per_second;
    if (!quiet)
      std::fprintf(stderr, "[optimize %s] generation %d/%d  best %.4f  mean %.4f  worst %.4f  %.1f eval/s  ETA %s\n",
                   scenario.name.c_str(), g.generation + 1, config.generations, g.best, g.mean, g.worst,
                   g.evals_per_second, common::FormatDuration(g.eta_s).c_str());
  };
  const optimize::RunResult result = optimizer.Run(run_options);
  write_effective();

  // The library returns the best candidate's metrics already averaged over its repetitions
  // (its evaluations_per_candidate seeds), so no re-evaluation is needed here.
  const walk::WalkParams best_params = tuning::WithGenome(base_params, tuning::GeneNames(config), result.best_genome);
  common::WriteFileAtomically(out_dir + "/best.yaml", loop::WalkParamsToYaml(best_params));
  if (result.best_fitness >= tuning::kInvalidFitness)
    std::fprintf(stderr,
                 "naowalk optimize: warning: no candidate had valid walk parameters; %s/best.yaml is "
                 "not a usable parameter file\n",
                 out_dir.c_str());

  common::Summary s;
  s.Add("scenario", scenario.name);
  s.Add("algorithm", optimize::AlgorithmName(config.algorithm));
  s.Add("controller", problem.controller);
  AddPolicyKeys(policy, s);
  s.Add("best_fitness", result.best_fitness);
  common::Summary genome;
  for (size_t i = 0; i < config.bounds.size(); ++i) {
    s.Add("best." + config.bounds[i].name, result.best_genome[i]);
    genome.Add(config.bounds[i].name, result.best_genome[i]);
  }
  s.Add("best_genome", genome);
  // best_mean_distance_x_m, best_mean_deviation_y_m, best_mean_fell (fraction of the
  // repetitions), best_mean_speed_x_mps.
  for (size_t m = 0; m < result.best_metrics.size() && m < tuning::MetricNames().size(); ++m)
    s.Add("best_mean_" + tuning::MetricNames()[m], result.best_metrics[m]);
  s.Add("evaluations", static_cast<long long>(result.evaluations));
  s.Add("generations", result.generations_done);
  s.Add("population", config.population);
  s.Add("evaluations_per_candidate", config.evaluations_per_candidate);
  s.Add("seed", static_cast<long long>(config.seed));
  s.Add("wall_time_s", result.wall_time_s);
  s.Add("evaluations_per_second", last_evals_per_second);
  s.Add("threads", evaluator->Parallelism());
  s.Add("mpi", use_mpi);
  s.Add("out", out_dir);
  std::fputs(s.ToText().c_str(), stdout);
  common::WriteFileAtomically(out_dir + "/summary.json", s.ToJson());
  return 0;
}

}  // namespace naowalk::cli
