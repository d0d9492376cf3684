// naowalk agent: the paper's controller playing one robot on an rcssserver3d, with the summary
// and per-tick log of naowalk walk.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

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

// <log>.config.yaml: what this run asked of which server, and the walk parameters.
void WriteAgentConfig(const std::string& log_path, const agent::AgentOptions& o, const loop::Scenario& scenario,
                      const walk::WalkParams& params, double seconds) {
  if (log_path.empty()) return;
  std::string walk_yaml;
  for (char c : loop::WalkParamsToYaml(params)) {
    if (walk_yaml.empty() || walk_yaml.back() == '\n') walk_yaml += "  ";
    walk_yaml += c;
  }
  std::ostringstream out;
  out << "# effective configuration of this naowalk agent run\nserver: {host: " << o.host << ", port: " << o.port
      << ", team: " << o.team << ", unum: " << o.unum << ", scene: " << o.scene << ", robot_type: " << o.robot_type
      << "}\nscenario: " << scenario.name << "\nseconds: " << common::FormatDouble(seconds)
      << "\nsettle_s: " << common::FormatDouble(o.settle_s) << "\ntimeout_s: " << common::FormatDouble(o.timeout_s)
      << "\nbeam: {x_m: " << common::FormatDouble(scenario.start_x_m)
      << ", y_m: " << common::FormatDouble(scenario.start_y_m)
      << ", yaw_rad: " << common::FormatDouble(scenario.start_yaw_rad) << "}\nwalk_params:\n"
      << walk_yaml;
  common::WriteFileAtomically(log_path + ".config.yaml", out.str());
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
      .AddNumber("timeout-s", "S", "longest wait for a server message (default 5)", 0.01, 3600.0);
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
  common::Progress progress(a.Flag("quiet"));

  auto model = std::make_shared<const sim::RobotModel>(sim::LoadRobotModel(DefaultModelPath(params.robot_type)));
  const std::string map_path = DataPath("models/nao_joint_map.csv");
  const std::vector<agent::AgentJoint> joints = agent::MapJoints(*model, loop::LoadJointMap(map_path), map_path);
  const std::unique_ptr<loop::Controller> controller = ControllerOption(a, *model, params);

  WalkOutputs outputs(a, *model, options.seconds);  // --log, checked before connecting
  WriteAgentConfig(a.String("log", ""), options, scenario, params, options.seconds);
  options.on_tick = outputs.Observer(progress, "agent", scenario.name, options.seconds);
  const auto start = std::chrono::steady_clock::now();
  const agent::AgentResult result =
      agent::RunAgent(*model, joints, loop::ResolveParamsSteps(scenario, params), *controller, options);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.Finish();

  if (result.status == agent::AgentStatus::kNotConnected) {  // nothing was played
    std::fprintf(stderr, "naowalk agent: %s\n", result.error.c_str());
    return 1;
  }
  // naowalk walk's keys, then the agent's own.
  const loop::RunSummary& r = result.summary;
  // seed 0: the server owns its randomness (beam noise); the timing is the server's own.
  common::Summary s = loop::RunReport(r, 0, "server", agent::ToString(result.status), wall);
  s.Add("ground_truth", result.ground_truth_from_server ? "server" : "odometry");
  s.Add("server", options.host + ":" + std::to_string(options.port));
  s.Add("robot_type", options.robot_type);
  s.Add("messages_received", static_cast<long long>(result.messages_received));
  s.Add("walk_ticks", static_cast<long long>(result.walk_ticks));
  outputs.Finish(r, TextOutput(a));  // the log of the ticks played, even after a fault
  PrintSummary(a, s);
  if (agent::IsFault(result.status)) {
    std::fprintf(stderr, "naowalk agent: %s\n", result.error.c_str());
    return 1;
  }
  return 0;
}

}  // namespace naowalk::cli
