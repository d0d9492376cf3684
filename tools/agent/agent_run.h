// One naowalk controller playing one robot on an rcssserver3d 0.7.x in agent sync mode.
//
// The session, as the server's transcripts show it (tests/data/simspark/transcripts/):
//   (scene PATH TYPE)                  -> the server builds the robot and sends perception 0
//   (init (unum N)(teamname T))(syn)   -> perception 1
//   (syn)                              -> perception 2, the one that names the team's side
//   placing, with the trainer (the monitor port, default):
//     (playMode PlayOn) and (agent ... (move X Y 0.4 DEG)): the soccer rules stop moving the
//     robot, which stands at the scenario's start wherever it is on the field
//   placing, without it (--no-trainer): (beam X Y DEG)(syn); the server keeps a beam in the own
//     half (x <= 0), and in BeforeKickOff moves a player who crosses into the other half
//   settle: the agent-side servo moves the joints to the controller's initial pose and holds it;
//     with the trainer, its last cycle moves the robot to the very pose naowalk's world beams it
//     to (sim::BeamLinkPoses: feet 0.5 mm above the ground, joints at the initial pose, at rest)
//   walk:   per perception P_k: controller(P_k) -> every effector's velocity, then (syn) -> P_k+1
//
// P_k+1 answers the velocities sent for P_k but was made before the server applied them, so
// they first show in P_k+2: the cycle that naowalk's world reproduces (closed_loop.h). A trainer
// command sent before the agent's message k acts in the same cycle (the server reads its agents,
// then its monitors, then steps), so it too first shows in P_k+2.
//
// Many walks per connection (AgentSession): each later walk places the robot again through the
// trainer and settles, so the connect and the scene (about 2 s of wall time) are paid once.
//
// Scoring: the server's ground truth when it sends the robot's own pose (a See carrying both
// mypos and myorien), else the controller's odometry (ControllerTelemetry's pelvis_est and foot
// yaws). Falls: the torso below the fall height (ground truth only), or the accelerometer's
// up direction, averaged over 0.5 s, tilted past the fall limit (both). A jump of the server's
// pose that no physics makes in one cycle (the soccer rules, a trainer) ends the walk before it
// is scored: status relocated.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/robot_model.h"
#include "sim/world_config.h"
#include "tools/agent/messages.h"
#include "tools/agent/perception.h"
#include "tools/common/summary.h"
#include "tools/loop/closed_loop.h"
#include "tools/loop/controller.h"
#include "tools/loop/policy_record.h"
#include "tools/loop/scenario.h"

namespace naowalk::agent {

struct AgentOptions {
  std::string host = "127.0.0.1";
  int port = 3100;
  std::string team = "naowalk";
  int unum = 1;
  std::string scene = kNaoScene;  // sent with the model's robot type
  int robot_type = 0;
  // After the placing: half moving to the initial pose, half holding it, with the loop's servo
  // stage at the controller's settings (so the settle holds the pose as its walk will).
  double settle_s = 2.0;
  double seconds = -1.0;   // walk duration; < 0: the scenario's
  double timeout_s = 5.0;  // for connecting and for every message
  // Place the robot through the trainer on the monitor port; false: the player protocol alone
  // (the beam, play mode BeforeKickOff, one walk per connection).
  bool trainer = true;
  int monitor_port = 3200;
  // Refuse to walk (status no_ground_truth) when the server sends no pose during the settle.
  bool require_ground_truth = false;
  size_t max_message_bytes = 1u << 20;
  sim::FallConfig fall;
  // After every walk tick, once the perception answering it has arrived (logs).
  std::function<void(const loop::TickView&)> on_tick;
};

enum class AgentStatus {
  kOk,            // walked the whole duration
  kFell,          // fell (a run ends there)
  kNotConnected,  // nobody listening, unresolvable host, connect timeout
  kTimeout,       // the server went silent
  kDisconnected,  // the server closed the connection
  kMalformed,     // a message that is not a valid perception
  kOversized,     // a length prefix of 0 or above the maximum
  kIoError,
  kRelocated,      // the server's pose jumped (soccer rules, a trainer): the walk ends before it
  kNoGroundTruth,  // require_ground_truth, and the server sent no pose during the settle
  kNotPlaced,      // no trainer for a later walk, or the robot is on the right side
};
const char* ToString(AgentStatus status);
bool IsFault(AgentStatus status);

struct AgentResult {
  // As naowalk walk's: distance, deviation and heading from the start of the walk to its end
  // or the fall. trajectory_hash hashes the bytes of every walk perception but its server clock
  // (time (now X)), which runs from the server's start.
  loop::RunSummary summary;
  AgentStatus status = AgentStatus::kOk;
  std::string error;  // one line when IsFault(status)
  bool ground_truth_from_server = false;
  long messages_received = 0;
  long walk_ticks = 0;
  int walk_index = 0;  // 0 for the connection's first walk
};

// The summary of `naowalk agent --json`: naowalk walk's keys (seed 0, timing "server", the
// controller's policy record), then ground_truth, server, trainer, robot_type,
// messages_received, walk_ticks, walk_index, and error (the one line) after a fault.
common::Summary AgentReport(const AgentResult& result, const AgentOptions& options, double wall_time_s,
                            const std::optional<loop::PolicyRecord>& policy);

// One connection to a server, on which walks are played one after the other. The first Run()
// connects; every later one re-places the robot through the trainer. A fault other than a fall
// or a relocation ends the connection: later walks then fail at once (status not_connected).
class AgentSession {
 public:
  // Throws std::invalid_argument for bad options (a team name the server cannot parse, a
  // non-positive timeout).
  AgentSession(const sim::RobotModel& model, std::vector<AgentJoint> joints, AgentOptions options);
  ~AgentSession();
  AgentSession(const AgentSession&) = delete;
  AgentSession& operator=(const AgentSession&) = delete;

  // Plays one walk. Never throws for what the server does: faults come back as a status and a
  // one-line error, with the summary of the walk so far. Throws std::invalid_argument for a
  // scenario that still has "params" step entries (loop::ResolveParamsSteps resolves them).
  AgentResult Run(const loop::Scenario& scenario, loop::Controller& controller);

  const AgentOptions& options() const { return options_; }
  int walks_played() const { return walks_; }

  struct Connection;  // the links and buffers (agent_run.cc)

 private:
  const sim::RobotModel& model_;
  std::vector<AgentJoint> joints_;
  AgentOptions options_;
  std::unique_ptr<Connection> connection_;
  int walks_ = 0;
};

// Without the trainer the soccer rules hold: in BeforeKickOff a player whose torso crosses into
// the opponent half (x >= 0) is put back 2.5 m. Empty if the walk's path, as naowalk's world
// predicts it (seed 0, SimSpark's defaults), stays 0.1 m inside the own half; else the reason.
std::string OwnHalfProblem(std::shared_ptr<const sim::RobotModel> model, const loop::Scenario& scenario,
                           loop::Controller& controller, double seconds);

// One walk on a connection of its own (AgentSession). Never throws for what the server does: faults come back as a
// status and a one-line error, with the summary of the walk so far. Throws std::invalid_argument
// for bad options (a team name the server cannot parse, a non-positive timeout) and for a
// scenario that still has "params" step entries (loop::ResolveParamsSteps resolves them).
AgentResult RunAgent(const sim::RobotModel& model, const std::vector<AgentJoint>& joints,
                     const loop::Scenario& scenario, loop::Controller& controller, const AgentOptions& options);

}  // namespace naowalk::agent
