// The one joint servo between a controller and the robot, owned by the loop (loop::Episode):
// SimSpark's hinge effectors take velocities, and a velocity sent in reply to perception n
// first acts one cycle later, so the servo works from perceived angles on the agent's side,
// every control period (kControlPeriodS):
//
//   v = clamp(kp (q_target - q), +-velocity limit of the joint)
//   q = q_perceived                                   without latency compensation
//   q = q_perceived + v_in_flight * kControlPeriodS   with it: the angle when v starts to act
//
// A controller states its settings (Controller::servo()); the paper's come from its walk
// parameters servo_kp_per_s and servo_latency_compensation. A controller that computes its own
// velocities (ControllerOutput::sends_velocities) has them passed through, limited the same way.
// Under Timing::kIdeal the world's in-world servo acts on the targets instead, with world.yaml's
// servo.kp_per_s (sim/world_config.h): the velocities sent here are then unused.
#pragma once

#include <vector>

#include "sim/robot_model.h"
#include "tools/loop/controller.h"

namespace naowalk::loop {

class ServoStage {
 public:
  // Velocity limits from the model's actuated joints (model order).
  ServoStage(const sim::RobotModel& model, const ServoSettings& settings);

  // Nothing in flight: as after a beam.
  void Reset();
  // The velocities to send for `out` (its targets, or its own velocities if it sends them), from
  // the perceived angles; every value finite and within its joint's limit. No allocation once
  // `velocity_radps` is sized.
  void Compute(const std::vector<double>& q_perceived, const ControllerOutput& out,
               std::vector<double>& velocity_radps);
  // The same for plain targets (the agent's settle, a hold).
  void Compute(const std::vector<double>& q_perceived, const std::vector<double>& q_target,
               std::vector<double>& velocity_radps);

  const ServoSettings& settings() const { return settings_; }
  // What was sent last cycle, per joint (rad/s): the velocity still to act.
  const std::vector<double>& in_flight() const { return in_flight_; }

 private:
  ServoSettings settings_;
  std::vector<double> velocity_limit_radps_;
  std::vector<double> in_flight_;
};

}  // namespace naowalk::loop
