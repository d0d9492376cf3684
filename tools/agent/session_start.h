// naowalk's world started as naowalk agent starts a walk on naowalk serve, in process.
//
// Over the protocol an agent cannot set joint angles: naowalk agent hangs the robot above its
// start, settles the joints with its servo and then has the trainer set it down (agent_run.h),
// so a served walk starts with the joints where the settle left them (within 0.01 degrees of
// the initial pose), not exactly at it as naowalk's own beam puts them. AgentStartBackend does
// to naowalk's world, call for call, what naowalk serve does to its world when naowalk agent
// connects, places and settles the robot (the scene, init, the trainer's PlayOn, ball, hang and
// move, the settle's velocities), then walks as the agent walks: its clock from 0 at the walk's
// first perception. A walk from it is the walk naowalk agent walks against naowalk serve, bit
// for bit: the same world trajectory hash, which naowalk serve logs at the session's end
// (`naowalk walk --start agent`; serve_test holds it). naowalk serve always has the ball (the
// real server's field does), so this world has it too, whatever `config` says of ball.enabled
// (its other ball settings apply): held at (0, 0, radius) in BeforeKickOff, as serve's rules
// hold it, until the trainer puts it where naowalk agent's trainer does; the self-collision
// rule waits for the trainer's PlayOn, as serve's does.
#pragma once

#include <memory>
#include <vector>

#include "sim/robot_model.h"
#include "sim/world_config.h"
#include "tools/loop/episode.h"

namespace naowalk::agent {

class AgentStartBackend : public loop::WorldBackend {
 public:
  // settle_s and unum as naowalk agent's AgentOptions (its defaults: 2 s, unum 1). The world is
  // `config` with the ball on.
  AgentStartBackend(std::shared_ptr<const sim::RobotModel> model, const sim::WorldConfig& config, double settle_s = 2.0,
                    int unum = 1);

  bool Start(uint64_t seed, const sim::BeamPose& beam, loop::ServoStage& servo) override;
  const sim::SensorReadings& sensors() const override { return sensors_; }
  sim::StepStatus Step() override;
  double time_s() const override { return sensors_.time_s; }
  std::string name() const override { return "naowalk's world, started as naowalk agent starts on a server"; }

 private:
  // One server cycle of `velocity_radps`; the perceived joint angles after it.
  void Cycle(const std::vector<double>& velocity_radps);
  // A trainer's move as naowalk serve reads the one naowalk agent writes (4 decimals).
  void TrainerMove(const Eigen::Vector3d& torso, double heading_deg);
  // A trainer's (ball ...) as naowalk serve reads the one naowalk agent writes (2 decimals).
  void TrainerBall(const Eigen::Vector2d& place);

  std::shared_ptr<const sim::RobotModel> model_;
  double ball_radius_m_;
  double settle_s_;
  int unum_;
  std::vector<double> zeros_, perceived_, target_, velocity_;
  sim::SensorReadings sensors_;  // the world's, on the agent's clock
  long walk_ticks_ = 0;
};

}  // namespace naowalk::agent
