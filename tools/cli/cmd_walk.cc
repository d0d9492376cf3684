// naowalk walk: one scenario, closed loop, with its summary, log, golden run and video.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "tools/agent/session_start.h"
#include "tools/cli/commands.h"
#include "tools/cli/walk_outputs.h"
#include "tools/common/atomic_file.h"
#include "tools/common/progress.h"
#include "tools/common/summary.h"
#include "tools/loop/closed_loop.h"
#include "tools/loop/paper_controller.h"
#include "tools/loop/run_report.h"

namespace naowalk::cli {

CommandLine WalkCommandLine() {
  CommandLine c("walk", "--scenario NAME [options]",
                "Runs one scenario closed loop on the simulated Nao and prints its summary.");
  c.AddText("scenario", "NAME", ScenarioHelp("a shipped scenario (configs/scenarios):"))
      .Required("a scenario name (forward, omni, ...)")
      .AddText("params", "F",
               "walk parameters YAML: a path, else a file name in configs/ (default: the scenario's params:, "
               "beside its file, then in configs/; else configs/walk_default.yaml)")
      .AddNumber("seconds", "S", "simulated time in s (default: the scenario's)", 0.02, 3600.0)
      .AddInteger("seed", "N", "seed of every random draw (default 1)", 0, 1LL << 62)
      .AddText("noise", "F", "sensor and start-pose noise YAML, a path or a name in configs/ (e.g. noise_ga.yaml)")
      .AddText("config", "F",
               "world YAML, a path or a name in configs/: physics, servos, sensors (default: world.yaml's values)");
  AddControllerOption(c);
  AddTimingOption(c);
  c.AddChoice("start", "S",
              "beam (default: naowalk's beam, the joints at the initial pose) or agent (as naowalk agent starts "
              "on naowalk serve: dropped, settled 2 s hanging, set down by the trainer; the walk then is the "
              "served one, bit for bit, whose trajectory_hash naowalk serve logs)",
              {"beam", "agent"});
  AddWalkOutputOptions(c, /*agent=*/false);
  c.AddFlag("quiet", "no progress on standard error");
  return c;
}

int RunWalk(const CommandLine& a) {
  CheckOutputOptions(a, {"log", "json", "golden", "video"});
  if (a.Has("frame")) CheckOutputPath(a, "frame", a.Path("frame"));
  const std::string configs = DataPath("configs");
  const loop::Scenario scenario = loop::LoadScenario(loop::ScenarioPath(configs, a.String("scenario", "")));
  const std::string params_path = a.Has("params") ? ConfigOption(a, "params") : loop::ParamsPath(scenario, configs);
  const walk::WalkParams params = loop::LoadWalkParams(params_path);
  sim::WorldConfig world_config =
      a.Has("config") ? sim::LoadWorldConfig(ConfigOption(a, "config")) : sim::WorldConfig{};
  ApplyTimingOption(a, world_config);
  loop::Scenario run_scenario = scenario;
  loop::NoiseConfig noise;
  if (a.Has("noise")) {
    noise = loop::LoadNoiseConfig(ConfigOption(a, "noise"));
    loop::ApplyNoise(noise, world_config, run_scenario);
  }
  loop::RunOptions options;
  options.seed = static_cast<uint64_t>(a.Integer("seed", 1));
  options.seconds = a.Number("seconds", scenario.seconds);
  common::Progress progress(a.Flag("quiet"));

  auto model = std::make_shared<const sim::RobotModel>(sim::LoadRobotModel(DefaultModelPath(params.robot_type)));
  const std::unique_ptr<loop::Controller> controller = ControllerOption(a, *model, params);
  const std::optional<loop::PolicyRecord> policy = PolicyRecordOption(a);
  const bool agent_start = a.String("start", "beam") == "agent";
  if (agent_start) world_config.ball.enabled = true;  // AgentStartBackend's world has naowalk serve's ball
  loop::ClosedLoop closed_loop =
      agent_start ? loop::ClosedLoop(model, std::make_unique<agent::AgentStartBackend>(model, world_config))
                  : loop::ClosedLoop(model, world_config);

  WalkOutputs outputs(a, *model, options.seconds);  // log, golden/check, video, frame
  outputs.WriteEffectiveConfig(run_scenario, options.seconds, a.String("controller", "paper"), params, world_config,
                               noise, options.seed, policy);
  options.on_tick = outputs.Observer(progress, "walk", scenario.name, options.seconds);
  const auto start = std::chrono::steady_clock::now();
  const loop::RunSummary r = closed_loop.Run(loop::ResolveParamsSteps(run_scenario, params), *controller, options);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.Finish();

  const common::Summary s = loop::RunReport(r, static_cast<long long>(r.seed), sim::ToString(world_config.timing),
                                            sim::ToString(r.final_status), wall, policy);
  const int status = outputs.Finish(r, TextOutput(a));
  PrintSummary(a, s);
  return status;
}

}  // namespace naowalk::cli
