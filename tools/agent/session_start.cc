#include "tools/agent/session_start.h"

#include <stdexcept>

#include "tools/agent/messages.h"
#include "tools/agent/settle.h"
#include "tools/protocol/messages_in.h"
#include "tools/protocol/placement.h"

namespace naowalk::agent {
namespace {

// naowalk serve's world: the configuration with the ball (server.h, ServeOptions::world).
sim::WorldConfig WithBall(sim::WorldConfig config) {
  config.ball.enabled = true;
  return config;
}

}  // namespace

AgentStartBackend::AgentStartBackend(std::shared_ptr<const sim::RobotModel> model, const sim::WorldConfig& config,
                                     double settle_s, int unum)
    : loop::WorldBackend(model, WithBall(config)),
      model_(std::move(model)),
      ball_radius_m_(config.ball.radius_m),
      settle_s_(settle_s),
      unum_(unum) {
  const size_t n = model_->actuated_joints.size();
  zeros_.assign(n, 0.0);
  target_.assign(n, 0.0);
  velocity_.assign(n, 0.0);
  perceived_.reserve(n);
}

void AgentStartBackend::Cycle(const std::vector<double>& velocity_radps) {
  sim::World& world = mutable_world();
  world.SetJointVelocityCommands(velocity_radps);
  world.Step();
  perceived_ = world.sensors().joint_angle_rad;
}

void AgentStartBackend::TrainerMove(const Eigen::Vector3d& torso, double heading_deg) {
  TrainerMoveWriter writer;
  protocol::TrainerMessageParser parser;
  std::vector<protocol::TrainerCommand> commands;
  if (!parser.Parse(writer.Write(unum_, TeamSide::kLeft, torso.x(), torso.y(), torso.z(), heading_deg), &commands) ||
      commands.size() != 1 || !commands[0].has_pos || !commands[0].has_rotation)
    throw std::logic_error("AgentStartBackend: naowalk serve would not read naowalk agent's move");
  const protocol::TrainerCommand& c = commands[0];
  mutable_world().Move(c.pos[0], c.pos[1], protocol::MoveHeadingRad(c.rotation_deg), c.pos[2]);
}

void AgentStartBackend::TrainerBall(const Eigen::Vector2d& place) {
  protocol::TrainerMessageParser parser;
  std::vector<protocol::TrainerCommand> commands;
  if (!parser.Parse(TrainerBallMessage(place.x(), place.y()), &commands) || commands.size() != 1 ||
      !commands[0].has_pos || !commands[0].has_vel)
    throw std::logic_error("AgentStartBackend: naowalk serve would not read naowalk agent's ball");
  const protocol::TrainerCommand& c = commands[0];
  mutable_world().SetBall(Eigen::Vector3d(c.pos[0], c.pos[1], c.pos[2]), Eigen::Vector3d(c.vel[0], c.vel[1], c.vel[2]));
}

// naowalk serve's cycle: the message's velocities, one step, the perception, then whatever came
// before the message (init, the trainer's commands) acts. naowalk agent's session, from
// AgentSession's Handshake, Place and Settle (agent_run.cc), with the trainer.
bool AgentStartBackend::Start(uint64_t seed, const sim::BeamPose& beam, loop::ServoStage& servo) {
  BuildWorld(seed);
  sim::World& world = mutable_world();
  // (scene ...): the robot drops in, joints at 0; perception 0.
  sim::BeamPose scene;
  scene.x_m = protocol::kScenePlacement.x_m;
  scene.y_m = protocol::kScenePlacement.y_m;
  scene.yaw_rad = protocol::kScenePlacement.yaw_rad;
  scene.torso_z_m = protocol::kScenePlacement.torso_z_m;
  world.Beam(scene);
  world.SetSelfCollisionRuleActive(false);  // BeforeKickOff: the soccer rules wait
  // In BeforeKickOff the server holds the ball at the centre spot after every cycle.
  const auto hold_ball = [&world, this] {
    world.SetBall(Eigen::Vector3d(0, 0, ball_radius_m_), Eigen::Vector3d::Zero());
  };
  // (init ...)(syn): a cycle, then the init's place.
  Cycle(zeros_);
  hold_ball();
  const protocol::Placement& init = protocol::kInitPlacement;
  world.Move(init.x_m, init.y_m, init.yaw_rad, init.torso_z_m);
  // The handshake's hold cycle, which names the side.
  Cycle(zeros_);
  hold_ball();
  // The trainer: PlayOn, the ball away, the robot hung above its start; a hold cycle, then the
  // ball's and the hang's moves act, in that order.
  const Eigen::Vector3d torso = BeamTorsoPosition(*model_, beam);
  const Eigen::Vector3d hang = torso + Eigen::Vector3d(0, 0, kHangM);
  const double heading_deg = beam.yaw_rad * 180.0 / M_PI;
  Cycle(zeros_);
  hold_ball();
  world.SetSelfCollisionRuleActive(true);  // PlayOn, from the next cycle on
  TrainerBall(BallPlace(beam.x_m, beam.y_m));
  TrainerMove(hang, heading_deg);
  // The settle, hanging: a move every cycle.
  const std::vector<double>& stand = beam.joint_angle_rad;
  const std::vector<double> from = perceived_;
  const long ticks = SettleTicks(settle_s_);
  for (long k = 0; k < ticks; ++k) {
    SettleTarget(from, stand, k, ticks, target_);
    servo.Compute(perceived_, target_, velocity_);
    Cycle(velocity_);
    TrainerMove(hang, heading_deg);
  }
  // The move to the start, then the cycle after it: the walk's first perception.
  servo.Compute(perceived_, stand, velocity_);
  Cycle(velocity_);
  TrainerMove(torso, heading_deg);
  servo.Compute(perceived_, stand, velocity_);
  Cycle(velocity_);
  servo.Reset();
  sensors_ = world.sensors();
  sensors_.time_s = 0.0;
  walk_ticks_ = 0;
  RefreshTruth();
  return true;
}

sim::StepStatus AgentStartBackend::Step() {
  const sim::StepStatus status = loop::WorldBackend::Step();
  sensors_ = mutable_world().sensors();
  // The agent's clock: the server's 2-decimal time since the walk's first perception.
  sensors_.time_s = static_cast<double>(2 * ++walk_ticks_) / 100.0;
  return status;
}

}  // namespace naowalk::agent
