#include "sim/agent_servo.h"

#include <algorithm>
#include <cmath>

namespace naowalk::sim {

AgentServo::AgentServo(const RobotModel& model, const AgentServoSettings& settings) : settings_(settings) {
  for (int joint : model.actuated_joints) velocity_limit_radps_.push_back(model.joints[joint].velocity_limit_radps);
  in_flight_.assign(velocity_limit_radps_.size(), 0.0);
}

void AgentServo::Reset() { std::fill(in_flight_.begin(), in_flight_.end(), 0.0); }

void AgentServo::Compute(const std::vector<double>& q_perceived, const std::vector<double>& q_target,
                         std::vector<double>& velocity_radps) {
  const size_t n = in_flight_.size();
  velocity_radps.resize(n);
  for (size_t i = 0; i < n; ++i) {
    double q = i < q_perceived.size() ? q_perceived[i] : NAN;
    if (settings_.latency_compensation) q += in_flight_[i] * settings_.step_s;
    const double target = i < q_target.size() ? q_target[i] : NAN;
    double v = settings_.kp_per_s * (target - q);
    if (!std::isfinite(v)) v = 0.0;
    v = std::clamp(v, -velocity_limit_radps_[i], velocity_limit_radps_[i]);
    velocity_radps[i] = v;
    in_flight_[i] = v;
  }
}

}  // namespace naowalk::sim
