// naowalk agent: the paper's controller playing one robot on an rcssserver3d, with the summary
// and per-tick log of naowalk walk.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <vector>

#include "sim/strict_yaml.h"
#include "tools/agent/agent_run.h"
#include "tools/agent/messages.h"
#include "tools/cli/commands.h"
#include "tools/cli/walk_outputs.h"
#include "tools/common/atomic_file.h"
#include "tools/common/progress.h"
#include "tools/common/summary.h"
#include "tools/loop/paper_controller.h"
#include "tools/loop/run_report.h"
#include "tools/loop/simspark_recording.h"

namespace naowalk::cli {
namespace {

// <log>.config.yaml: what this run asked of which server, the controller and its policy, and
// the walk parameters.
void WriteAgentConfig(const std::string& log_path, const agent::AgentOptions& o, const loop::Scenario& scenario,
                      const walk::WalkParams& params, double seconds, const std::string& controller,
                      const std::optional<loop::PolicyRecord>& policy) {
  if (log_path.empty()) return;
  sim::YamlWriter w;
  w.BeginMap("server").Key("host", o.host).Key("port", o.port).Key("team", o.team).Key("unum", o.unum);
  w.Key("scene", o.scene).Key("robot_type", o.robot_type).EndMap();
  w.Key("scenario", scenario.name).Key("controller", controller);
  AddPolicyKeys(policy, w);
  w.Key("seconds", seconds).Key("settle_s", o.settle_s).Key("timeout_s", o.timeout_s);
  w.BeginMap("beam").Key("x_m", scenario.start_x_m).Key("y_m", scenario.start_y_m);
  w.Key("yaw_rad", scenario.start_yaw_rad).EndMap().Document("walk_params", loop::WalkParamsToYaml(params));
  common::WriteFileAtomically(log_path + ".config.yaml",
                              "# effective configuration of this naowalk agent run\n" + w.Finish());
}

}  // namespace

CommandLine AgentCommandLine() {
  CommandLine c("agent", "--scenario NAME [options]",
                "Plays one robot on an rcssserver3d 0.7.x with a controller (sync mode; see docs/agent.md in the data "
                "directory).");
  c.AddText("scenario", "NAME", ScenarioHelp("the scenario to walk (its start is the beam, its commands the walk):"))
      .Required("a scenario name (forward, omni, ...)")
      .AddText("params", "F", "walk parameters YAML (default: the scenario's params:)")
      .AddText("host", "H", "server address (default 127.0.0.1)")
      .AddInteger("port", "P", "agent port (default 3100)", 1, 65535)
      .AddText("team", "NAME", "team name (default naowalk)")
      .AddInteger("unum", "N", "player number 1..11 (default 1)", 1, 11)
      .AddInteger("robot-type", "N", "SimSpark robot type 0..4 (default: the parameters' robot_type)", 0, 4)
      .AddNumber("seconds", "S", "walking time in s (default: the scenario's)", 0.02, 3600.0)
      .AddNumber("settle-s", "S", "time to reach and hold the initial pose after the beam (default 2)", 0.0, 60.0)
      .AddNumber("timeout-s", "S", "longest wait for a server message (default 5)", 0.01, 3600.0)
      .AddInteger("monitor-port", "P", "the server's monitor port, where the trainer places the robot (default 3200)",
                  1, 65535)
      .AddFlag("no-trainer",
               "the player protocol alone: beam, play mode BeforeKickOff, one walk; a scenario whose path leaves the "
               "own half is refused")
      .AddFlag("require-ground-truth", "fail (status no_ground_truth) unless the server sends the robot's pose")
      .AddInteger("walks", "N", "walks on one connection, the robot placed again by the trainer (default 1)", 1,
                  100000);
  AddControllerOption(c);
  AddWalkOutputOptions(c, /*agent=*/true);
  c.AddText("json", "OUT", "the summary as JSON (- for standard output)")
      .AddFlag("quiet", "no progress on standard error");
  return c;
}

int RunAgent(const CommandLine& a) {
  CheckOutputOptions(a, {"log", "json"});
  const std::string configs = DataPath("configs");
  const loop::Scenario scenario = loop::LoadScenario(loop::ScenarioPath(configs, a.String("scenario", "")));
  const std::string params_path = a.Has("params") ? ConfigOption(a, "params") : loop::ParamsPath(scenario, configs);
  walk::WalkParams params = loop::LoadWalkParams(params_path);
  params.robot_type = static_cast<int>(a.Integer("robot-type", params.robot_type));

  agent::AgentOptions options;
  options.host = a.String("host", options.host);
  options.port = static_cast<int>(a.Integer("port", options.port));
  options.team = a.String("team", options.team);
  if (!agent::IsValidTeamName(options.team))
    a.Fail("team", "1..64 letters, digits, '_' or '-'", common::QuoteInput(options.team));
  options.unum = static_cast<int>(a.Integer("unum", options.unum));
  options.robot_type = params.robot_type;
  options.seconds = a.Number("seconds", scenario.seconds);
  options.timeout_s = a.Number("timeout-s", options.timeout_s);
  options.settle_s = a.Number("settle-s", options.settle_s);
  options.monitor_port = static_cast<int>(a.Integer("monitor-port", options.monitor_port));
  options.trainer = !a.Flag("no-trainer");
  options.require_ground_truth = a.Flag("require-ground-truth");
  const long walks = a.Integer("walks", 1);
  if (walks > 1 && !options.trainer)
    a.Fail("walks", "1 with --no-trainer (only the trainer places the robot again)", std::to_string(walks));
  if (walks > 1 && a.Has("log")) a.Fail("walks", "1 with --log (a log records one walk)", std::to_string(walks));
  common::Progress progress(a.Flag("quiet"));

  auto model = std::make_shared<const sim::RobotModel>(sim::LoadRobotModel(DefaultModelPath(params.robot_type)));
  const std::string map_path = DataPath("models/nao_joint_map.csv");
  const std::vector<agent::AgentJoint> joints = agent::MapJoints(*model, loop::LoadJointMap(map_path), map_path);
  const std::unique_ptr<loop::Controller> controller = ControllerOption(a, *model, params);
  const loop::Scenario resolved = loop::ResolveParamsSteps(scenario, params);
  if (!options.trainer) {
    const std::string problem = agent::OwnHalfProblem(model, resolved, *controller, options.seconds);
    if (!problem.empty()) throw std::runtime_error("--no-trainer: " + problem);
  }

  WalkOutputs outputs(a, *model, options.seconds);  // --log, checked before connecting
  const std::optional<loop::PolicyRecord> policy = PolicyRecordOption(a);
  WriteAgentConfig(a.String("log", ""), options, scenario, params, options.seconds, a.String("controller", "paper"),
                   policy);
  options.on_tick = outputs.Observer(progress, "agent", scenario.name, options.seconds);
  agent::AgentSession session(*model, joints, options);
  std::vector<common::Summary> json_walks;
  int status = 0;
  bool warned_odometry = false;
  for (long k = 0; k < walks; ++k) {
    const auto start = std::chrono::steady_clock::now();
    const agent::AgentResult result = session.Run(resolved, *controller);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.Finish();
    if (result.status == agent::AgentStatus::kNotConnected && result.walk_ticks == 0 && k == 0) {
      std::fprintf(stderr, "naowalk agent: %s\n", result.error.c_str());  // nothing was played
      return 1;
    }
    if (!result.ground_truth_from_server && !warned_odometry && result.walk_ticks > 0) {
      std::fprintf(stderr,
                   "naowalk agent: the server sent no pose (mypos and myorien): distances, heading and falls are the "
                   "controller's odometry, which read a forward walk 15%% long (docs/agent.md: the scene settings "
                   "that send the pose; --require-ground-truth makes this an error)\n");
      warned_odometry = true;
    }
    const common::Summary s = agent::AgentReport(result, options, wall, policy);
    if (k == 0) outputs.Finish(result.summary, TextOutput(a));  // the log of the ticks played, even after a fault
    if (walks == 1) {
      PrintSummary(a, s);
    } else {
      if (!JsonToStdout(a)) std::printf("%s# walk %ld of %ld\n%s", k ? "\n" : "", k + 1, walks, s.ToText().c_str());
      json_walks.push_back(s);
    }
    if (agent::IsFault(result.status)) {
      std::fprintf(stderr, "naowalk agent: %s\n", result.error.c_str());
      status = 1;
    }
  }
  if (walks > 1)
    if (auto json = a.OptionalString("json")) WriteOutput(*json, common::JsonArray(json_walks));
  return status;
}

}  // namespace naowalk::cli
