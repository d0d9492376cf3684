#include "tools/loop/residual_observation.h"

#include <algorithm>
#include <cmath>

#include "tools/loop/controller.h"

namespace naowalk::loop {

void ActuatedJointLimits(const sim::RobotModel& model, std::vector<double>& lower_rad, std::vector<double>& upper_rad) {
  lower_rad.clear();
  upper_rad.clear();
  for (int j : model.actuated_joints) {
    const sim::JointSpec& joint = model.joints[j];
    const bool limited = joint.type == sim::JointType::kRevolute;
    lower_rad.push_back(limited ? joint.lower_rad : -M_PI);
    upper_rad.push_back(limited ? joint.upper_rad : M_PI);
  }
}

int ResidualObservationSize(int joints, bool engine_part, bool step_part) {
  constexpr int kSensorExtras = 3 + 3 + 2 + 2 + 2 + 1;  // gyro, accel, contacts, forces, clock, time
  constexpr int kEngineExtras = 4 + 1 + 1;              // phase one-hot, support foot, phase time
  constexpr int kStepExtras = 2;                        // planned heading and lateral offset
  return 2 * joints + kSensorExtras + (engine_part ? joints + kEngineExtras : 0) + (step_part ? kStepExtras : 0);
}

void WriteResidualObservation(const ResidualObservationInput& in, float* obs) {
  const sim::SensorReadings& s = *in.sensors;
  const int n = static_cast<int>(s.joint_angle_rad.size());
  float* o = obs;
  // A dead world's perception may hold NaN: the observation stays finite (zeros there).
  auto put = [&o](double v) { *o++ = std::isfinite(v) ? static_cast<float>(v) : 0.0f; };
  for (int i = 0; i < n; ++i) put(s.joint_angle_rad[i]);
  for (int i = 0; i < n; ++i) put(s.joint_rate_radps[i]);
  for (int k = 0; k < 3; ++k) put(s.gyro_T[k]);
  for (int k = 0; k < 3; ++k) put(s.accel_T[k]);
  for (int side = 0; side < 2; ++side) put(s.feet[side].in_contact ? 1.0 : 0.0);
  for (int side = 0; side < 2; ++side) put(s.feet[side].force_F.z());
  // A clock at the gait's period (two single supports), for policies without memory.
  const walk::WalkParams& p = *in.params;
  const double period_s = 2.0 * (p.t_ss_s + p.t_ds_s);
  const double t = static_cast<double>(in.tick) * kControlPeriodS;
  put(std::sin(2.0 * M_PI * t / period_s));
  put(std::cos(2.0 * M_PI * t / period_s));
  put(static_cast<double>(in.tick) / static_cast<double>(in.episode_ticks));
  if (!in.engine_part) return;
  for (int i = 0; i < n; ++i) put((*in.engine_q_target)[i]);
  const walk::EngineOutput& e = *in.engine;
  const bool started = in.tick > 0;
  const walk::WalkPhase phase = started ? e.phase : walk::WalkPhase::kIdle;
  for (walk::WalkPhase q : {walk::WalkPhase::kIdle, walk::WalkPhase::kInitialize, walk::WalkPhase::kSingleSupport,
                            walk::WalkPhase::kDoubleSupport})
    put(phase == q ? 1.0 : 0.0);
  put(started && phase == walk::WalkPhase::kSingleSupport ? (e.support_foot == walk::Foot::kLeft ? 1.0 : -1.0) : 0.0);
  put(started ? e.phase_time_s / p.t_ss_s : 0.0);
  if (!in.step_part) return;
  // The engine's own odometry (its planned feet, from the episode's start): what the turn and
  // sideways offsets have done so far, which the sensors above do not show.
  put(started ? std::atan2(std::sin(e.left_foot_W.yaw_rad) + std::sin(e.right_foot_W.yaw_rad),
                           std::cos(e.left_foot_W.yaw_rad) + std::cos(e.right_foot_W.yaw_rad))
              : 0.0);
  put(started ? 0.5 * (e.left_foot_W.y_m + e.right_foot_W.y_m) : 0.0);
}

void AddStepResidual(const float* action, double scale_x_m, double scale_y_m, double scale_theta_rad,
                     StepCommand& command, double& effort) {
  double a[3];
  for (int k = 0; k < 3; ++k) {
    a[k] = std::clamp(static_cast<double>(action[k]), -1.0, 1.0);
    effort += a[k] * a[k];
  }
  if (command.walk) {  // a zero action leaves the command bit for bit
    command.step_x_m += scale_x_m * a[0];
    command.step_y_m += scale_y_m * a[1];
    command.step_theta_rad += scale_theta_rad * a[2];
  }
}

void AddJointResidual(const float* action, const int* joints, int count, double scale_rad,
                      const std::vector<double>& engine_q, const std::vector<double>& lower_rad,
                      const std::vector<double>& upper_rad, std::vector<double>& q_target, double& effort) {
  for (int k = 0; k < count; ++k) {
    const int i = joints[k];
    const double a = std::clamp(static_cast<double>(action[k]), -1.0, 1.0);
    effort += a * a;
    q_target[i] = std::clamp(engine_q[i] + scale_rad * a, lower_rad[i], upper_rad[i]);
  }
}

}  // namespace naowalk::loop
