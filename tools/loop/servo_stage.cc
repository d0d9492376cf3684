#include "tools/loop/servo_stage.h"

#include <algorithm>
#include <cmath>

namespace naowalk::loop {

ServoStage::ServoStage(const sim::RobotModel& model, const ServoSettings& settings) : settings_(settings) {
  for (int joint : model.actuated_joints) velocity_limit_radps_.push_back(model.joints[joint].velocity_limit_radps);
  in_flight_.assign(velocity_limit_radps_.size(), 0.0);
}

void ServoStage::Reset() { std::fill(in_flight_.begin(), in_flight_.end(), 0.0); }

void ServoStage::Compute(const std::vector<double>& q_perceived, const ControllerOutput& out,
                         std::vector<double>& velocity_radps) {
  if (!out.sends_velocities) {
    Compute(q_perceived, out.q_target, velocity_radps);
    return;
  }
  const size_t n = velocity_limit_radps_.size();
  velocity_radps.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const double v = i < out.joint_velocity_radps.size() ? out.joint_velocity_radps[i] : 0.0;
    velocity_radps[i] = std::isfinite(v) ? std::clamp(v, -velocity_limit_radps_[i], velocity_limit_radps_[i]) : 0.0;
    in_flight_[i] = velocity_radps[i];
  }
}

void ServoStage::Compute(const std::vector<double>& q_perceived, const std::vector<double>& q_target,
                         std::vector<double>& velocity_radps) {
  const size_t n = in_flight_.size();
  velocity_radps.resize(n);
  for (size_t i = 0; i < n; ++i) {
    double q = i < q_perceived.size() ? q_perceived[i] : NAN;
    if (settings_.latency_compensation) q += in_flight_[i] * kControlPeriodS;
    const double target = i < q_target.size() ? q_target[i] : NAN;
    double v = settings_.kp_per_s * (target - q);
    if (!std::isfinite(v)) v = 0.0;
    v = std::clamp(v, -velocity_limit_radps_[i], velocity_limit_radps_[i]);
    velocity_radps[i] = v;
    in_flight_[i] = v;
  }
}

}  // namespace naowalk::loop
