#include "tools/loop/run_task.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tools/loop/paper_controller.h"
#include "tools/loop/residual_observation.h"
#include "walk/nao_joints.h"

namespace naowalk::loop {
namespace {

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

const TaskSetting* FindSetting(const std::string& name) {
  for (const TaskSetting& s : RunSettingTable())
    if (name == s.name) return &s;
  return nullptr;
}

std::string KnownSettings() {
  std::string known;
  for (const TaskSetting& s : RunSettingTable()) known += (known.empty() ? "" : ", ") + std::string(s.name);
  return known;
}

// The leg's joint angles that put its sole at `sole` (T frame), level with the ground when the
// torso leans forward by lean_rad: the hip yaw-pitch at 0, the hip roll towards the ankle, the
// knee and hip pitch by the law of cosines in the leg's plane, the ankle pitch for the sole's
// pitch and the ankle roll against the hip roll; each within its limits. Closed form (the
// step primitive's tick cannot afford iterations): it leaves out the small coupling of the hip
// roll with the pitch chain, within a few millimetres of the sole asked for.
walk::LegAngles PrimitiveLegAngles(const walk::LegGeometry& g, walk::Foot foot, const Eigen::Vector3d& sole,
                                   double lean_rad) {
  const Eigen::Matrix3d sole_R = Eigen::AngleAxisd(-lean_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d ankle = sole - sole_R * (g.roll_to_sole + g.ankle_to_roll);
  const Eigen::Vector3d d = ankle - g.HipAnchor(foot);
  const double hip_roll = std::atan2(d.y(), -d.z());
  const double down = std::hypot(d.y(), d.z());  // in the rolled leg's plane
  const double thigh = std::hypot(g.hip_to_knee.x(), g.hip_to_knee.z());
  const double shank = -g.knee_to_ankle.z();
  const double thigh_offset = std::atan2(g.hip_to_knee.x(), -g.hip_to_knee.z());
  const double reach_sq = d.x() * d.x() + down * down;
  const double cos_inner = std::clamp((reach_sq - thigh * thigh - shank * shank) / (2.0 * thigh * shank), -1.0, 1.0);
  const double bend = std::acos(cos_inner);  // knee + thigh_offset
  const double knee = bend - thigh_offset;
  const double hip_pitch =
      thigh_offset - std::atan2(d.x(), down) - std::atan2(shank * std::sin(bend), thigh + shank * std::cos(bend));
  const double ankle_pitch = -lean_rad - hip_pitch - knee;
  walk::LegAngles q = {0.0, hip_roll, hip_pitch, knee, ankle_pitch, -hip_roll};
  const walk::LegAngles low = g.QMin(foot), high = g.QMax(foot);
  for (int k = 0; k < 6; ++k) q[k] = std::clamp(q[k], low[k], high[k]);
  return q;
}

bool IsRunJoint(const std::string& name) {
  return name != "HeadYaw" && name != "HeadPitch" && name.find("HipYawPitch") == std::string::npos;
}

}  // namespace

const std::vector<TaskSetting>& RunSettingTable() {
  static const std::vector<TaskSetting> table = {
      {"stride_period_s", &RunSettings::stride_period_s, 0.08, 2.0, "s",
       "the clock's period: one left and one right step (FCP's run: 0.32 s)"},
      {"ramp_s", &RunSettings::ramp_s, 0.0, 5.0, "s", "the action's scale rises from 0 to 1 over this time"},
      {"action_scale_rad", &RunSettings::action_scale_rad, 0.0, 2.0, "rad",
       "an action of +-1 moves a joint's target this far from the stand pose"},
      {"action_smoothing", &RunSettings::action_smoothing, 0.0, 0.99, "",
       "s in a = s a_previous + (1 - s) a_new (0: none)"},
      {"servo_kp_per_s", &RunSettings::servo_kp_per_s, 1.0, 99.0, "1/s",
       "the servo stage's gain (velocity per rad of error, with latency compensation)"},
      {"primitive", &RunSettings::primitive, 0.0, 1.0, "", "the action's base: 0 the stand pose, 1 the step primitive"},
      {"duty", &RunSettings::duty, 0.2, 0.8, "", "step primitive: the share of its stride a sole stands"},
      {"step_length_m", &RunSettings::step_length_m, 0.0, 0.3, "m", "step primitive: a sole's sweep while it stands"},
      {"lift_m", &RunSettings::lift_m, 0.0, 0.12, "m", "step primitive: the swing's height"},
      {"stance_height_m", &RunSettings::stance_height_m, 0.12, 0.27, "m",
       "step primitive: the sole below the hip anchor while it stands"},
      {"push_m", &RunSettings::push_m, 0.0, 0.06, "m", "step primitive: the leg's extension at mid-stance"},
      {"foot_x_m", &RunSettings::foot_x_m, -0.1, 0.1, "m", "step primitive: the middle of the sweep, ahead of the hip"},
      {"foot_width_m", &RunSettings::foot_width_m, -0.05, 0.08, "m",
       "step primitive: each sole out from its hip anchor"},
      {"lean_rad", &RunSettings::lean_rad, -0.3, 0.6, "rad", "step primitive: the torso's forward lean"},
      {"arm_swing_rad", &RunSettings::arm_swing_rad, -1.0, 1.0, "rad",
       "step primitive: the shoulders' pitch swing against the legs"},
  };
  return table;
}

void CheckRunSettings(const RunSettings& settings) {
  for (const TaskSetting& s : RunSettingTable()) {
    const double value = settings.*s.member;
    if (!(value >= s.min && value <= s.max))
      throw std::invalid_argument("run: " + std::string(s.name) + ": expected a number in [" + Number(s.min) + ", " +
                                  Number(s.max) + "]" + (*s.unit ? std::string(" ") + s.unit : "") + ", got " +
                                  Number(value));
  }
}

void SetRunSetting(RunSettings& settings, const std::string& name, double value) {
  const TaskSetting* s = FindSetting(name);
  if (!s) throw std::invalid_argument("run: expected a setting of " + KnownSettings() + ", got \"" + name + "\"");
  settings.*s->member = value;
}

double GetRunSetting(const RunSettings& settings, const std::string& name) {
  const TaskSetting* s = FindSetting(name);
  if (!s) throw std::invalid_argument("run: expected a setting of " + KnownSettings() + ", got \"" + name + "\"");
  return settings.*s->member;
}

RunSettings RunSettingsOf(const MlpPolicy& policy) {
  RunSettings settings;
  for (const auto& [name, value] : policy.task_settings()) SetRunSetting(settings, name, value);
  return settings;
}

std::vector<int> RunJoints(const sim::RobotModel& model) {
  std::vector<int> joints;
  for (size_t i = 0; i < model.actuated_joints.size(); ++i)
    if (IsRunJoint(model.joints[model.actuated_joints[i]].name)) joints.push_back(static_cast<int>(i));
  return joints;
}

int RunObservationSize(const sim::RobotModel& model) {
  return 2 * static_cast<int>(model.actuated_joints.size()) + 3 + 3 + 2 * 6 + 5;
}

std::vector<std::string> RunObservationNames(const sim::RobotModel& model) {
  std::vector<std::string> names;
  for (int j : model.actuated_joints) names.push_back("joint_angle_rad:" + model.joints[j].name);
  for (int j : model.actuated_joints) names.push_back("joint_rate_radps:" + model.joints[j].name);
  for (const char* name :
       {"gyro_T_radps:x", "gyro_T_radps:y", "gyro_T_radps:z", "accel_T_mps2:x", "accel_T_mps2:y", "accel_T_mps2:z"})
    names.push_back(name);
  for (const char* side : {"left", "right"})
    for (const char* name : {"foot_contact:", "foot_force_n:x:", "foot_force_n:y:", "foot_force_n:z:",
                             "foot_force_point_m:x:", "foot_force_point_m:y:"})
      names.push_back(name + std::string(side));
  for (const char* name : {"clock:sin_phase", "clock:cos_phase", "clock:sin_2phase", "clock:cos_2phase", "ramp"})
    names.push_back(name);
  return names;
}

RunController::RunController(const sim::RobotModel& model, const walk::WalkParams& params, const RunSettings& settings,
                             std::shared_ptr<const MlpPolicy> policy)
    : settings_(settings), policy_(std::move(policy)) {
  CheckRunSettings(settings_);
  stand_ = PaperWalkController(model, params).InitialPose();
  action_joint_ = RunJoints(model);
  geometry_ = LegGeometryOfModel(model, params.robot_type);
  for (int side = 0; side < 2; ++side) {
    const int first = walk::FirstLegJoint(side == 0 ? walk::Foot::kLeft : walk::Foot::kRight);
    for (int k = 0; k < 6; ++k) leg_index_[side][k] = model.FindActuated(walk::kJointNames[first + k]);
    shoulder_pitch_index_[side] = model.FindActuated(side == 0 ? "LShoulderPitch" : "RShoulderPitch");
  }
  primitive_q_ = stand_;
  observation_size_ = RunObservationSize(model);
  ActuatedJointLimits(model, lower_rad_, upper_rad_);
  if (policy_) {
    if (policy_->task() != "run")
      throw std::invalid_argument(policy_->source() + ": task: expected run, got " + policy_->task());
    if (policy_->observation_size() != observation_size_ || policy_->action_size() != action_size())
      throw std::invalid_argument(
          policy_->source() + ": expected a run policy of " + std::to_string(observation_size_) + " observations and " +
          std::to_string(action_size()) + " actions for " + model.source + ", got " +
          std::to_string(policy_->observation_size()) + " and " + std::to_string(policy_->action_size()));
  }
  observation_.assign(static_cast<size_t>(observation_size_), 0.0f);
  action_.assign(static_cast<size_t>(action_size()), 0.0f);
  smoothed_.assign(static_cast<size_t>(action_size()), 0.0);
  if (policy_) workspace_ = policy_->MakeWorkspace();
  Reset();
}

void RunController::Reset() {
  tick_ = 0;
  std::fill(smoothed_.begin(), smoothed_.end(), 0.0);
  std::fill(action_.begin(), action_.end(), 0.0f);
}

void RunController::SetAction(const float* action) { std::copy(action, action + action_size(), action_.begin()); }

void RunController::WriteObservation(const sim::SensorReadings& sensors, float* obs) const {
  auto put = [&obs](double value) { *obs++ = std::isfinite(value) ? static_cast<float>(value) : 0.0f; };
  for (double q : sensors.joint_angle_rad) put(q);
  for (double v : sensors.joint_rate_radps) put(v);
  for (int k = 0; k < 3; ++k) put(sensors.gyro_T[k]);
  for (int k = 0; k < 3; ++k) put(sensors.accel_T[k]);
  for (const sim::FootSensor& foot : sensors.feet) {
    put(foot.in_contact ? 1.0 : 0.0);
    for (int k = 0; k < 3; ++k) put(foot.force_F[k]);
    put(foot.in_contact ? foot.cop_F.x() : 0.0);
    put(foot.in_contact ? foot.cop_F.y() : 0.0);
  }
  const double t = static_cast<double>(tick_) * kControlPeriodS;
  const double phase = 2.0 * M_PI * std::fmod(t / settings_.stride_period_s, 1.0);
  put(std::sin(phase));
  put(std::cos(phase));
  put(std::sin(2.0 * phase));
  put(std::cos(2.0 * phase));
  put(settings_.ramp_s > 0.0 ? std::min(1.0, t / settings_.ramp_s) : 1.0);
}

void RunController::Tick(const sim::SensorReadings& sensors, const StepCommand& /*command*/, ControllerOutput& out) {
  if (policy_) {
    WriteObservation(sensors, observation_.data());
    policy_->Evaluate(observation_.data(), action_.data(), workspace_);
  }
  const double t = static_cast<double>(tick_) * kControlPeriodS;
  const double ramp = settings_.ramp_s > 0.0 ? std::min(1.0, t / settings_.ramp_s) : 1.0;
  const double s = settings_.action_smoothing;
  std::copy(stand_.begin(), stand_.end(), out.q_target.begin());
  if (settings_.primitive > 0.5) {
    StepPrimitive(t, primitive_q_);
    for (size_t j = 0; j < stand_.size(); ++j) out.q_target[j] = (1.0 - ramp) * stand_[j] + ramp * primitive_q_[j];
  }
  for (size_t k = 0; k < action_joint_.size(); ++k) {
    const double a = std::isfinite(action_[k]) ? std::clamp(static_cast<double>(action_[k]), -1.0, 1.0) : 0.0;
    smoothed_[k] = s * smoothed_[k] + (1.0 - s) * a;
    const int j = action_joint_[k];
    out.q_target[j] =
        std::clamp(out.q_target[j] + ramp * settings_.action_scale_rad * smoothed_[k], lower_rad_[j], upper_rad_[j]);
  }
  out.sends_velocities = false;
  // The phase as the feet perceive it, for logs: flight, single support on one foot, double.
  out.telemetry = ControllerTelemetry{};
  const bool left = sensors.feet[0].in_contact, right = sensors.feet[1].in_contact;
  out.telemetry.phase = left && right ? "double" : left ? "left" : right ? "right" : "flight";
  out.telemetry.support_foot = left && !right ? 0 : right && !left ? 1 : -1;
  ++tick_;
}

void RunController::StepPrimitive(double t, std::vector<double>& q) const {
  const RunSettings& p = settings_;
  const double stride = std::fmod(t / p.stride_period_s, 1.0);
  const Eigen::Matrix3d lean = Eigen::AngleAxisd(p.lean_rad, Eigen::Vector3d::UnitY()).toRotationMatrix().transpose();
  for (int side = 0; side < 2; ++side) {
    const walk::Foot foot = side == 0 ? walk::Foot::kLeft : walk::Foot::kRight;
    const double psi = std::fmod(stride + 0.5 * side, 1.0);  // this leg's phase: stance from 0
    double x = 0.0, z = -p.stance_height_m;
    if (psi < p.duty) {
      const double u = psi / p.duty;
      x = p.foot_x_m + p.step_length_m * (0.5 - u);
      z -= p.push_m * std::sin(M_PI * u);
    } else {
      const double u = (psi - p.duty) / (1.0 - p.duty);
      const double smooth = u * u * (3.0 - 2.0 * u);
      x = p.foot_x_m + p.step_length_m * (smooth - 0.5);
      z += p.lift_m * std::sin(M_PI * u);
    }
    const double y = side == 0 ? p.foot_width_m : -p.foot_width_m;
    const Eigen::Vector3d sole = geometry_.HipAnchor(foot) + lean * Eigen::Vector3d(x, y, z);
    const walk::LegAngles angles = PrimitiveLegAngles(geometry_, foot, sole, p.lean_rad);
    for (int k = 0; k < 6; ++k)
      if (leg_index_[side][k] >= 0) q[leg_index_[side][k]] = angles[k];
    // The arm swings with the other leg: forward (negative pitch) while that leg swings forward.
    const int arm = shoulder_pitch_index_[side];
    if (arm >= 0) q[arm] = stand_[arm] + p.arm_swing_rad * std::cos(2.0 * M_PI * stride + M_PI * side);
  }
}

}  // namespace naowalk::loop
