#include "tools/loop/residual_policy_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tools/loop/residual_observation.h"

namespace naowalk::loop {
namespace {

// gyro: the observation's roll and pitch rate (rad/s, as float32 in the observation).
bool GateOpens(const MlpPolicy& p, const float* gyro) {
  return (p.gate_roll_rate_radps() > 0.0 && std::abs(static_cast<double>(gyro[0])) > p.gate_roll_rate_radps()) ||
         (p.gate_pitch_rate_radps() > 0.0 && std::abs(static_cast<double>(gyro[1])) > p.gate_pitch_rate_radps());
}

}  // namespace

ResidualPolicyController::ResidualPolicyController(const sim::RobotModel& model, const walk::WalkParams& params,
                                                   std::shared_ptr<const MlpPolicy> policy)
    : engine_(model, params), policy_(std::move(policy)), params_(params) {
  const MlpPolicy& p = *policy_;
  const int n = static_cast<int>(model.actuated_joints.size());
  step_part_ = p.residual() != "joints";
  if (p.residual() != "step") {
    if (p.residual_joints().empty()) {
      for (int i = 0; i < n; ++i) action_joint_.push_back(i);
    } else {
      for (const std::string& name : p.residual_joints()) {
        const int i = model.FindActuated(name);
        if (i < 0)
          throw std::invalid_argument(p.source() + ": residual_joints: expected actuated joints of " + model.source +
                                      ", got \"" + name + "\"");
        action_joint_.push_back(i);
      }
    }
  }
  const int observation_size = ResidualObservationSize(n, true, step_part_);
  const int action_size = (step_part_ ? 3 : 0) + static_cast<int>(action_joint_.size());
  if (p.observation_size() != observation_size || p.action_size() != action_size)
    throw std::invalid_argument(p.source() + ": expected a policy of " + std::to_string(observation_size) +
                                " observations and " + std::to_string(action_size) + " actions for " + model.source +
                                " with residual " + p.residual() + ", got " + std::to_string(p.observation_size()) +
                                " and " + std::to_string(p.action_size()));
  ActuatedJointLimits(model, lower_rad_, upper_rad_);
  episode_ticks_ = std::max(1L, std::lround(p.episode_seconds() / kControlPeriodS));
  gyro_index_ = 2 * n;  // after the joint angles and rates (residual_observation.h)
  gate_hold_ticks_ = std::lround(p.gate_hold_s() / kControlPeriodS);
  observation_.assign(static_cast<size_t>(observation_size), 0.0f);
  action_.assign(static_cast<size_t>(action_size), 0.0f);
  workspace_ = p.MakeWorkspace();
  Reset();
}

void ResidualPolicyController::Reset() {
  engine_.Reset();
  tick_ = 0;
  gate_open_ticks_ = 0;
  engine_q_ = engine_.InitialPose();
}

void ResidualPolicyController::Tick(const sim::SensorReadings& sensors, const StepCommand& command,
                                    ControllerOutput& out) {
  ResidualObservationInput in;
  in.sensors = &sensors;
  in.engine = &engine_.last_output();
  in.engine_q_target = &engine_q_;
  in.params = &params_;
  in.tick = tick_;
  in.episode_ticks = episode_ticks_;
  in.engine_part = true;
  in.step_part = step_part_;
  WriteResidualObservation(in, observation_.data());
  const MlpPolicy& p = *policy_;
  if (p.gated() && GateOpens(p, observation_.data() + gyro_index_)) gate_open_ticks_ = gate_hold_ticks_;
  if (!p.gated() || gate_open_ticks_ > 0) {
    policy_->Evaluate(observation_.data(), action_.data(), workspace_);
    if (gate_open_ticks_ > 0) --gate_open_ticks_;
  } else {
    std::fill(action_.begin(), action_.end(), 0.0f);  // a zero residual: the engine alone, bit for bit
  }
  StepCommand walked = command;
  const int step = step_part_ ? 3 : 0;
  double effort = 0.0;  // the environment's reward term, unused here
  if (step_part_)
    AddStepResidual(action_.data(), p.step_scale_x_m(), p.step_scale_y_m(), p.step_scale_theta_rad(), walked, effort);
  engine_.Tick(sensors, walked, out);
  std::copy(out.q_target.begin(), out.q_target.end(), engine_q_.begin());
  AddJointResidual(action_.data() + step, action_joint_.data(), static_cast<int>(action_joint_.size()),
                   p.residual_scale_rad(), engine_q_, lower_rad_, upper_rad_, out.q_target, effort);
  ++tick_;
}

}  // namespace naowalk::loop
