#include "tools/loop/servo_stage.h"

#include <algorithm>
#include <cmath>

namespace naowalk::loop {

ServoStage::ServoStage(const sim::RobotModel& model, const ServoSettings& settings)
    : settings_(settings),
      servo_(model, sim::AgentServoSettings{settings.kp_per_s, settings.latency_compensation, kControlPeriodS}) {
  for (int joint : model.actuated_joints) velocity_limit_radps_.push_back(model.joints[joint].velocity_limit_radps);
}

void ServoStage::Reset() { servo_.Reset(); }

void ServoStage::Compute(const std::vector<double>& q_perceived, const ControllerOutput& out,
                         std::vector<double>& velocity_radps) {
  if (!out.sends_velocities) {
    servo_.Compute(q_perceived, out.q_target, velocity_radps);
    return;
  }
  const size_t n = velocity_limit_radps_.size();
  velocity_radps.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const double v = i < out.joint_velocity_radps.size() ? out.joint_velocity_radps[i] : 0.0;
    velocity_radps[i] = std::isfinite(v) ? std::clamp(v, -velocity_limit_radps_[i], velocity_limit_radps_[i]) : 0.0;
  }
  servo_.SetInFlight(velocity_radps);
}

void ServoStage::Compute(const std::vector<double>& q_perceived, const std::vector<double>& q_target,
                         std::vector<double>& velocity_radps) {
  servo_.Compute(q_perceived, q_target, velocity_radps);
}

}  // namespace naowalk::loop
