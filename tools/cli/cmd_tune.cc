// naowalk tune: search, robust pick and validation of a scenario's walk in one run
// (tools/optimize/walk_tune.h), writing DIR/walk.yaml, report.json and curve.csv.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "sim/strict_yaml.h"
#include "tools/agent/agent_run.h"
#include "tools/agent/server_link.h"
#include "tools/cli/commands.h"
#include "tools/common/atomic_file.h"
#include "tools/common/summary.h"
#include "tools/loop/closed_loop.h"
#include "tools/loop/controller_registry.h"
#include "tools/loop/noise_file.h"
#include "tools/loop/walk_params_file.h"
#include "tools/optimize/walk_tune.h"
#ifdef NAOWALK_HAVE_MPI
#include "tools/optimize/mpi_batch_evaluator.h"
#endif

namespace naowalk::cli {
namespace {

// DIR/curve.png by tools/scripts/plot.py tune (Debian's python3 with matplotlib); "" if drawn,
// else why not. The run's figures do not depend on it.
std::string DrawCurve(const std::string& dir) {
  const std::string python = "/usr/bin/python3", script = DataPath("tools/scripts/plot.py");
  if (!std::filesystem::exists(python) || !std::filesystem::exists(script)) return "no " + python + " or " + script;
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return "fork failed";
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    execl(python.c_str(), python.c_str(), script.c_str(), "tune", dir.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  return "plot.py tune exited with " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
         " (python3-matplotlib missing?)";
}

// The default start: the shipped tuned walk of the scenario for the robot type (forward:
// walk_forward_ga.yaml for type 0, walk_forward_type<N>.yaml for the others), else the
// scenario's own parameters (the hand set for forward).
std::string DefaultTuneStart(const std::string& configs, const loop::Scenario& scenario, int robot_type) {
  if (scenario.name == "forward") {
    const std::string tuned = configs + (robot_type == 0 ? "/walk_forward_ga.yaml"
                                                         : "/walk_forward_type" + std::to_string(robot_type) + ".yaml");
    if (std::filesystem::exists(tuned)) return tuned;
  }
  return loop::ParamsPath(scenario, configs);
}

// The starts of --server's walks: the scenario's, then 2 cm and 2 degrees away from it.
struct StartOffset {
  double dx_m, dy_m, dyaw_rad;
};
constexpr StartOffset kServerStarts[] = {{0, 0, 0},     {0.02, 0, 0},     {-0.02, 0, 0},     {0, 0.02, 0},
                                         {0, -0.02, 0}, {0, 0, 0.034907}, {0, 0, -0.034907}, {0.02, 0.02, 0}};
constexpr int kMaxServerStarts = static_cast<int>(sizeof(kServerStarts) / sizeof(kServerStarts[0]));

struct ServerCheck {
  std::string host;
  int port = 3100, monitor_port = 3200, starts = 5;
};

// HOST:PORT of --server.
ServerCheck ParseServer(const CommandLine& a) {
  ServerCheck c;
  const std::string text = a.String("server", "");
  const size_t colon = text.rfind(':');
  char* end = nullptr;
  const long port = colon == std::string::npos ? 0 : std::strtol(text.c_str() + colon + 1, &end, 10);
  if (colon == std::string::npos || colon == 0 || end == text.c_str() + colon + 1 || *end != '\0' || port < 1 ||
      port > 65535)
    a.Fail("server", "HOST:PORT (an rcssserver3d's agent port, e.g. 127.0.0.1:3100)", common::QuoteInput(text));
  c.host = text.substr(0, colon);
  c.port = static_cast<int>(port);
  c.monitor_port = static_cast<int>(a.Integer("monitor-port", 3200));
  c.starts = static_cast<int>(a.Integer("server-starts", 5));
  return c;
}

// The tuned set walked from each start in naowalk's world (SimSpark's defaults, no noise: a
// server without beam noise) and on the server through the agent, one connection for all. Adds
// "server" to report.json and writes server.csv; returns the summary lines, or throws
// std::runtime_error after writing them if the server failed.
void CheckOnServer(const ServerCheck& c, const tuning::TuneSettings& s, const walk::WalkParams& params,
                   const std::string& controller_name, common::Summary& summary) {
  const loop::Scenario base = loop::ResolveParamsSteps(s.problem.scenario, params);
  const std::string map_path = DataPath("models/nao_joint_map.csv");
  agent::AgentOptions options;
  options.host = c.host;
  options.port = c.port;
  options.monitor_port = c.monitor_port;
  options.robot_type = params.robot_type;
  options.seconds = s.problem.seconds;
  agent::AgentSession session(*s.problem.model,
                              agent::MapJoints(*s.problem.model, loop::LoadJointMap(map_path), map_path), options);
  loop::ClosedLoop world(s.problem.model, sim::WorldConfig{});
  std::string csv =
      "start,dx_m,dy_m,dyaw_rad,naowalk_progress_rate,naowalk_fell,server_progress_rate,server_fell,"
      "server_status,server_ground_truth\n";
  std::vector<common::Summary> walks;
  double world_sum = 0, server_sum = 0;
  int world_falls = 0, server_falls = 0, played = 0;
  std::string error;
  for (int k = 0; k < c.starts; ++k) {
    loop::Scenario scenario = base;
    scenario.start_x_m += kServerStarts[k].dx_m;
    scenario.start_y_m += kServerStarts[k].dy_m;
    scenario.start_yaw_rad += kServerStarts[k].dyaw_rad;
    scenario.beam_noise_xy_m = scenario.beam_noise_yaw_rad = 0.0;
    const std::unique_ptr<loop::Controller> controller =
        loop::MakeController(controller_name, *s.problem.model, params, s.problem.policy);
    loop::RunOptions run;
    run.seed = 0;
    run.seconds = s.problem.seconds;
    const loop::RunSummary predicted = world.Run(scenario, *controller, run);
    const agent::AgentResult on_server = session.Run(scenario, *controller);
    if (agent::IsFault(on_server.status)) {  // the start counts on neither side
      error = on_server.error;
      break;
    }
    ++played;
    world_sum += predicted.progress_rate;
    world_falls += predicted.fell;
    server_sum += on_server.summary.progress_rate;
    server_falls += on_server.summary.fell;
    const std::string gt = on_server.ground_truth_from_server ? "server" : "odometry";
    csv += std::to_string(k) + "," + common::FormatDouble(kServerStarts[k].dx_m) + "," +
           common::FormatDouble(kServerStarts[k].dy_m) + "," + common::FormatDouble(kServerStarts[k].dyaw_rad) + "," +
           common::FormatDouble(predicted.progress_rate) + "," + (predicted.fell ? "true" : "false") + "," +
           common::FormatDouble(on_server.summary.progress_rate) + "," + (on_server.summary.fell ? "true" : "false") +
           "," + agent::ToString(on_server.status) + "," + gt + "\n";
    common::Summary walk;
    walk.Add("naowalk_progress_rate", predicted.progress_rate);
    walk.Add("naowalk_fell", predicted.fell);
    walk.Add("server_progress_rate", on_server.summary.progress_rate);
    walk.Add("server_fell", on_server.summary.fell);
    walk.Add("server_ground_truth", gt);
    walks.push_back(walk);
  }
  common::WriteFileAtomically(s.out_dir + "/server.csv", csv);
  common::Summary server;
  server.Add("server", c.host + ":" + std::to_string(c.port));
  server.Add("starts", played);
  if (played > 0) {
    server.Add("naowalk_mean_progress_rate", world_sum / played);
    server.Add("naowalk_falls", world_falls);
    server.Add("server_mean_progress_rate", server_sum / played);
    server.Add("server_falls", server_falls);
  }
  if (!error.empty()) server.Add("error", error);
  server.Add("walks", walks);
  // report.json gains the "server" object.
  const std::string report_path = s.out_dir + "/report.json";
  common::Summary report = common::Summary::FromJson(common::ReadFile(report_path), report_path);
  report.Add("server", server);
  common::WriteFileAtomically(report_path, report.ToJson());
  if (played > 0) {
    summary.Add("server_mean_progress_rate", server_sum / played);
    summary.Add("server_falls", server_falls);
    summary.Add("server_starts", played);
    summary.Add("naowalk_mean_progress_rate_same_starts", world_sum / played);
  }
  if (!error.empty()) throw std::runtime_error("--server: " + error + " (the tuned walk is in " + s.out_dir + ")");
}

}  // namespace

CommandLine TuneCommandLine() {
  CommandLine c("tune", "--scenario NAME --out DIR (--budget-walks W | --budget-s S) [options]",
                "Tunes a scenario's walk in one run: CMA-ES search, robust pick, validation on fresh seeds.");
  c.AddText("scenario", "NAME", ScenarioHelp("the scenario to tune:"))
      .Required("a scenario name (forward, map-left, map-turn-left, ...)")
      .AddText("out", "DIR", "output directory (refused if it holds a run, unless --resume)")
      .Required("an output directory")
      .AddInteger("budget-walks", "W", "walks of the whole run: search, pick and validation", 1, 1LL << 40)
      .AddNumber("budget-s", "S", "wall time of the whole run in s (search, pick and validation)", 1.0, 1e7)
      .Exclusive("budget-walks", "budget-s")
      .AddText("params", "F",
               "start walk parameters YAML (default: the scenario's shipped tuned walk for the robot type, "
               "forward: walk_forward_ga.yaml or walk_forward_type<N>.yaml; else the scenario's params)")
      .AddInteger("robot-type", "N", "SimSpark robot type 0..4 (default: the start parameters')", 0, 4)
      .AddText("config", "F",
               "optimiser YAML (default: CMA-ES as configs/cma_forward_plain.yaml, the scenario's bounds)")
      .AddInteger("population", "P", "override the config's population", 2, 100000)
      .AddInteger("walks-per-candidate", "N", "override the config's evaluations_per_candidate", 1, 1000)
      .AddInteger("threads", "T", "evaluation threads, 0 = all cores (results do not depend on it)", 0, 1024)
      .AddFlag("mpi", "split every batch of walks over MPI ranks, under mpirun (results do not depend on the ranks)")
      .AddText("server", "HOST:PORT",
               "also walk the tuned set on an rcssserver3d through the agent, from several starts (report.json's "
               "server, server.csv)")
      .AddInteger("monitor-port", "P", "the server's monitor port for the trainer (default 3200)", 1, 65535)
      .AddInteger("server-starts", "N",
                  "starts walked on the server: the scenario's and 2 cm / 2 deg off it "
                  "(default 5)",
                  1, kMaxServerStarts)
      .AddInteger("seed", "S", "override the config's seed", 0, 1LL << 62)
      .AddInteger("selection-seeds", "K", "seeds of the pick, 3001.. (default 10)", 1, tuning::kMaxSeeds)
      .AddInteger("validation-seeds", "V", "fresh seeds of the validation, 1001.. (default 20)", 1, tuning::kMaxSeeds)
      .AddInteger("pick-candidates", "C", "generations' bests the pick walks, at most (default 8)", 1, 1000)
      .AddText("noise", "F", "noise of every walk (default configs/noise_ga.yaml)")
      .AddNumber("seconds", "S", "simulated time per walk in s (default: the scenario's)", 0.02, 3600.0);
  AddControllerOption(c);
  c.AddFlag("resume", "continue the run in DIR (a finished run redoes its pick and validation)")
      .AddFlag("quiet", "no progress on standard error");
  return c;
}

int RunTune(const CommandLine& a, int argc, char** argv) {
  if (!a.Has("budget-walks") && !a.Has("budget-s"))
    a.Fail("budget-walks", "--budget-walks W or --budget-s S", "neither");
  const std::string configs = DataPath("configs");
  const std::vector<std::string> genome_names = tuning::GenomeNames();

  // The experiment: scenario, start parameters, noise (as `naowalk walk --noise`).
  const loop::Scenario scenario = loop::LoadScenario(loop::ScenarioPath(configs, a.String("scenario", "")));
  const std::string params_path =
      a.Has("params") ? ConfigOption(a, "params")
                      : DefaultTuneStart(configs, scenario, static_cast<int>(a.Integer("robot-type", 0)));
  walk::WalkParams start = loop::LoadWalkParams(params_path);
  start.robot_type = static_cast<int>(a.Integer("robot-type", start.robot_type));
  const std::string noise_path = ConfigOption(a, "noise", configs + "/noise_ga.yaml");
  const loop::NoiseConfig noise = loop::LoadNoiseConfig(noise_path);

  // The search: the given config, or the scenario's default; the start is its initial guess.
  std::string config_source;
  optimize::OptimizerConfig config;
  if (a.Has("config")) {
    config_source = ConfigOption(a, "config");
    config = optimize::LoadOptimizerConfig(config_source, genome_names);
  } else {
    try {
      config = tuning::DefaultTuneConfig(configs, scenario.name, &config_source);
    } catch (const std::invalid_argument& e) {
      throw common::UsageError("naowalk tune: --scenario " + scenario.name + ": " + e.what());
    }
  }
  tuning::CheckBoundsInsideFields(config, config_source);
  if (a.Has("population")) config.population = static_cast<int>(a.Integer("population", 0));
  if (a.Has("walks-per-candidate"))
    config.evaluations_per_candidate = static_cast<int>(a.Integer("walks-per-candidate", 0));
  if (a.Has("seed")) config.seed = static_cast<uint64_t>(a.Integer("seed", 0));
  int clamped = 0;
  config = tuning::WithStart(config, start, &clamped);
  try {
    optimize::ValidateOptimizerConfig(config, genome_names, config_source + " with command-line overrides");
  } catch (const std::runtime_error& e) {
    throw common::UsageError(std::string("naowalk tune: ") + e.what());
  }
  const bool use_mpi = a.Flag("mpi") || UnderMpiRun();
#ifndef NAOWALK_HAVE_MPI
  // Every rank would otherwise run the whole tuning into the same directory.
  if (use_mpi) a.Fail("mpi", "a naowalk built with -DNAOWALK_WITH_MPI=ON for --mpi or mpirun", "a build without MPI");
#endif
  const int threads = a.Integer("threads", 0) > 0 ? static_cast<int>(a.Integer("threads", 0))
                                                  : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  tuning::TuneSettings s;
  sim::WorldConfig world_config;
  loop::Scenario run_scenario = scenario;
  loop::ApplyNoise(noise, world_config, run_scenario);
  s.problem.model = std::make_shared<const sim::RobotModel>(sim::LoadRobotModel(DefaultModelPath(start.robot_type)));
  s.problem.world = world_config;
  s.problem.scenario = run_scenario;
  s.problem.base_params = start;
  s.problem.gene_names = tuning::GeneNames(config);
  s.problem.seconds = a.Number("seconds", scenario.seconds);
  s.problem.controller = a.String("controller", "paper");
  s.problem.policy = PolicyOption(a);
  ControllerOption(a, *s.problem.model, start);  // a controller that refuses the start set fails here
  s.config = config;
  s.budget_walks = a.Integer("budget-walks", 0);
  s.budget_s = a.Number("budget-s", 0.0);
  s.selection_seeds = static_cast<int>(a.Integer("selection-seeds", 10));
  s.validation_seeds = static_cast<int>(a.Integer("validation-seeds", 20));
  s.pick_candidates = static_cast<int>(a.Integer("pick-candidates", 8));
  s.threads = threads;
  s.out_dir = a.String("out", "");
  s.resume = a.Flag("resume");
  for (int i = 0; i < argc; ++i) s.command += (i ? " " : "") + std::string(argv[i]);
  if (!a.Flag("quiet")) s.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  try {
    tuning::CheckTuneSettings(s);
  } catch (const std::invalid_argument& e) {
    throw common::UsageError(std::string("naowalk tune: ") + e.what());
  }

  std::optional<ServerCheck> server;
  if (a.Has("server")) {
    server = ParseServer(a);
    try {  // before hours of tuning: is anybody there?
      agent::ServerLink probe(server->host, server->port, 5000, 1024);
      agent::ServerLink trainer(server->host, server->monitor_port, 5000, 1024, "monitors (the trainer)");
    } catch (const agent::AgentError& e) {
      throw std::runtime_error(std::string("--server: ") + e.what());
    }
  }

  sim::YamlWriter w;
  w.Key("scenario", scenario.name)
      .Key("seconds", s.problem.seconds)
      .Key("search_config", config_source)
      .Key("params_file", params_path)
      .Key("start_genes_clamped_into_bounds", clamped)
      .Key("noise_file", noise_path)
      .Key("seed", static_cast<unsigned long long>(config.seed))
      .Key("budget_walks", static_cast<long long>(s.budget_walks))
      .Key("budget_s", s.budget_s)
      .Key("selection_seeds", s.selection_seeds)
      .Key("selection_first_seed", static_cast<unsigned long long>(tuning::kFirstSelectionSeed))
      .Key("validation_seeds", s.validation_seeds)
      .Key("validation_first_seed", static_cast<unsigned long long>(tuning::kFirstValidationSeed))
      .Key("pick_candidates", s.pick_candidates)
      .Key("controller", s.problem.controller);
  AddPolicyKeys(loop::RecordPolicy(s.problem.policy.get()), w);
  w.Document("start_params", loop::WalkParamsToYaml(start))
      .Document("world", sim::WorldConfigToYaml(world_config))
      .Document("noise", loop::NoiseConfigToYaml(noise));
  s.effective_yaml =
      "# effective configuration of this naowalk tune run (the search's: search/config.yaml)\n" + w.Finish();

#ifdef NAOWALK_HAVE_MPI
  // The session first, so that it finalises after every evaluator. Rank 0 tunes and writes every
  // file; the others serve its two evaluators in turn (walk_tune.h: EvaluatorMaker).
  std::unique_ptr<optimize::MpiSession> mpi_session;
  if (use_mpi) {
    mpi_session = std::make_unique<optimize::MpiSession>(&argc, &argv);
    if (mpi_session->rank() != 0) {
      for (const optimize::EvaluatorFactory& factory :
           {tuning::MakeWalkEvaluatorFactory(s.problem), tuning::MakeSeedScoreFactory(s.problem)})
        optimize::MpiBatchEvaluator(factory, threads).ServeUntilStopped();
      return 0;
    }
    s.make_evaluator = [threads](optimize::EvaluatorFactory factory) -> std::unique_ptr<optimize::BatchEvaluator> {
      return std::make_unique<optimize::MpiBatchEvaluator>(std::move(factory), threads);
    };
    if (s.progress) s.progress("[tune] MPI with " + std::to_string(mpi_session->size()) + " ranks");
  }
#endif
  const tuning::TuneResult r = tuning::Tune(s);
  common::Summary summary;
  summary.Add("scenario", scenario.name);
  AddPolicyKeys(loop::RecordPolicy(s.problem.policy.get()), summary);
  summary.Add("validated_mean_progress_rate", r.validation.mean_progress_rate);
  summary.Add("validated_min_progress_rate", r.validation.min_progress_rate);
  summary.Add("validation_falls", r.validation.falls);
  summary.Add("validation_seeds", r.validation.seeds);
  summary.Add("picked_generation", r.picked_generation);
  summary.Add("walks", static_cast<long long>(r.search_walks + r.pick_walks + r.validation_walks));
  summary.Add("wall_time_s", r.wall_time_s);
  summary.Add("out", s.out_dir);
  if (server) CheckOnServer(*server, s, r.params, s.problem.controller, summary);
  const std::string plot_problem = DrawCurve(s.out_dir);
  summary.Add("plot", plot_problem.empty() ? s.out_dir + "/curve.png" : "none: " + plot_problem);
  std::fputs(summary.ToText().c_str(), stdout);
  return 0;
}

}  // namespace naowalk::cli
