// The joint servo of a SimSpark agent: joint targets in, the joint velocities to send out.
// SimSpark's hinge effectors take velocities (rad/s), and a velocity sent in reply to
// perception n first acts one cycle later (sim::Timing::kSimSpark), so the servo lives on the
// controller's side and works from perceived angles:
//
//   v = clamp(kp (q_target - q), +-velocity limit of the joint)
//   q = q_perceived                          without latency compensation
//   q = q_perceived + v_in_flight * step     with it: the angle when v starts to act, where
//                                            v_in_flight is what this servo sent last cycle
//
// It belongs to the agent, not to the world; sim/ keeps it so that every user of a World can
// hold or track a pose. The paper's controller sets it from the walk parameters
// servo_kp_per_s and servo_latency_compensation.
#pragma once

#include <vector>

#include "sim/robot_model.h"

namespace naowalk::sim {

struct AgentServoSettings {
  double kp_per_s = 40.0;
  bool latency_compensation = true;
  double step_s = 0.02;
};

class AgentServo {
 public:
  // Velocity limits come from the model's actuated joints (model order).
  AgentServo(const RobotModel& model, const AgentServoSettings& settings);

  // Nothing in flight: as after a beam.
  void Reset();
  // Fills `velocity_radps` (one per actuated joint, model order) and remembers it as the
  // velocity in flight. Every output is finite and within its joint's limit: a non-finite
  // target or angle gives 0 for that joint. No allocation once the output is sized.
  void Compute(const std::vector<double>& q_perceived, const std::vector<double>& q_target,
               std::vector<double>& velocity_radps);

  // Velocities sent some other way (already within the limits), remembered as in flight.
  void SetInFlight(const std::vector<double>& velocity_radps) { in_flight_ = velocity_radps; }

  const AgentServoSettings& settings() const { return settings_; }
  const std::vector<double>& in_flight() const { return in_flight_; }

 private:
  AgentServoSettings settings_;
  std::vector<double> velocity_limit_radps_;
  std::vector<double> in_flight_;
};

}  // namespace naowalk::sim
