// One naowalk controller playing one robot on an rcssserver3d 0.7.x in agent sync mode.
//
// The session, as the server's transcripts show it (tests/data/simspark/transcripts/):
//   (scene PATH TYPE)                  -> the server builds the robot and sends perception 0
//   (init (unum N)(teamname T))(syn)   -> perception 1
//   (beam X Y DEG)(syn)                -> perception 2; the beamed pose shows from perception 3
//                                         (the scenario's start, field frame; the server clamps
//                                         x into the own half, x <= 0)
//   settle: the agent-side servo moves the joints to the controller's initial pose and holds it
//   walk:   per perception P_k: controller(P_k) -> every effector's velocity, then (syn) -> P_k+1
//
// P_k+1 answers the velocities sent for P_k but was made before the server applied them, so
// they first show in P_k+2: the cycle that naowalk's world reproduces (closed_loop.h).
//
// Scoring: the server's ground truth when it sends the robot's own pose (a See carrying both
// mypos and myorien), else the controller's odometry (ControllerTelemetry's pelvis_est and foot
// yaws). Falls: the torso below the fall height (ground truth only), or the accelerometer's
// up direction, averaged over 0.5 s, tilted past the fall limit (both).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sim/robot_model.h"
#include "sim/world_config.h"
#include "tools/agent/perception.h"
#include "tools/loop/closed_loop.h"
#include "tools/loop/controller.h"
#include "tools/loop/scenario.h"

namespace naowalk::agent {

struct AgentOptions {
  std::string host = "127.0.0.1";
  int port = 3100;
  std::string team = "naowalk";
  int unum = 1;
  std::string scene = "rsg/agent/nao/nao_hetero.rsg";  // sent with the model's robot type
  int robot_type = 0;
  // After the beam: half moving to the initial pose, half holding it, with the loop's servo
  // stage at the controller's settings (so the settle holds the pose as its walk will).
  double settle_s = 2.0;
  double seconds = -1.0;   // walk duration; < 0: the scenario's
  double timeout_s = 5.0;  // for connecting and for every message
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
};
const char* ToString(AgentStatus status);
bool IsFault(AgentStatus status);

struct AgentResult {
  // As naowalk walk's: distance, deviation and heading from the start of the walk to its end
  // or the fall. trajectory_hash hashes the bytes of every walk perception.
  loop::RunSummary summary;
  AgentStatus status = AgentStatus::kOk;
  std::string error;  // one line when IsFault(status)
  bool ground_truth_from_server = false;
  long messages_received = 0;
  long walk_ticks = 0;
};

// Plays the session above. Never throws for what the server does: faults come back as a
// status and a one-line error, with the summary of the walk so far. Throws std::invalid_argument
// for bad options (a team name the server cannot parse, a non-positive timeout) and for a
// scenario that still has "params" step entries (loop::ResolveParamsSteps resolves them).
AgentResult RunAgent(const sim::RobotModel& model, const std::vector<AgentJoint>& joints,
                     const loop::Scenario& scenario, loop::Controller& controller, const AgentOptions& options);

}  // namespace naowalk::agent
