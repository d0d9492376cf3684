// The running task: go as far forward as possible in 10 s from the standing pose, on what an
// agent perceives from a stock server. One class, RunController, is both the task's action and
// observation (for naowalk.Env's task "run") and the player of a trained run policy (--policy),
// so that what a policy saw while it learned is what it sees in naowalk walk and naowalk agent.
//
// Each 0.02 s tick, at time t since the episode's start:
//   observation  joint angles (n), joint rates (n, from the last two perceived angles), gyro (3),
//                accelerometer (3), per foot (left, right): contact, force (3, foot frame, N) and
//                its point (x, y, foot frame, m); the clock: sin and cos of the stride phase
//                phi = 2 pi t / stride_period_s and of 2 phi; the ramp r = min(1, t / ramp_s).
//   action       one component per joint of the arms and legs but the hip yaw-pitch (RunJoints):
//                target = base + r * action_scale_rad * a, with a the action clamped to [-1, 1]
//                and smoothed (a = s a_previous + (1 - s) a), clamped to the joint's limits.
//   base         primitive 0: the stand pose. primitive 1: (1 - r) stand + r step(phi), a step
//                primitive by leg inverse kinematics: each sole, in the hip frame leaned forward
//                by lean_rad, stands for duty of its stride (the left from phi = 0, the right half
//                a stride later), sweeping back over step_length_m from foot_x_m + step_length_m
//                / 2 at stance_height_m below the hip, pushed push_m further down at mid-stance;
//                then swings forward (a smoothstep), lift_m up at mid-swing; foot_width_m out
//                from the hip; the arms swing arm_swing_rad against the legs. The head holds.
// The targets go through the loop's servo stage (servo_kp_per_s, latency compensation) and act
// one cycle later, as every controller's do. The stand pose is the paper engine's, from the run's
// walk parameters (the run scenario's walk_forward_ga.yaml). The telemetry's phase names the
// feet's perceived contact (flight, left, right, double), so a run log shows the flight phases.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "tools/loop/controller.h"
#include "tools/loop/mlp_policy.h"
#include "walk/leg_kinematics.h"
#include "walk/walk_params.h"

namespace naowalk::loop {

// The run task's settings. RunSettingTable() gives each one's name, range and meaning: the one
// table that the checks, the Python bindings and defaults and the policy file's header read.
struct RunSettings {
  // The clock, the action and the servo.
  double stride_period_s = 0.32, ramp_s = 0.5, action_scale_rad = 1.0, action_smoothing = 0.0, servo_kp_per_s = 60.0;
  // The step primitive (primitive = 1; see the file comment): its timing, sweep, heights, feet and
  // posture.
  double primitive = 0.0, duty = 0.5, step_length_m = 0.08, lift_m = 0.03, stance_height_m = 0.2, push_m = 0.0;
  double foot_x_m = 0.0, foot_width_m = 0.0, lean_rad = 0.1, arm_swing_rad = 0.2;
};

// One numeric setting of a learning task.
struct TaskSetting {
  const char* name;
  double RunSettings::*member;
  double min, max;
  const char* unit;
  const char* meaning;
};
const std::vector<TaskSetting>& RunSettingTable();

// Throws std::invalid_argument "run: <name>: expected a number in [min, max] <unit>, got x".
void CheckRunSettings(const RunSettings& settings);
// By name: throws std::invalid_argument naming the known settings for an unknown one.
void SetRunSetting(RunSettings& settings, const std::string& name, double value);
double GetRunSetting(const RunSettings& settings, const std::string& name);
// A run policy's settings (its file's task_settings, checked when it was read).
RunSettings RunSettingsOf(const MlpPolicy& policy);

// The actuated joints the action moves, in action order (model order).
std::vector<int> RunJoints(const sim::RobotModel& model);
int RunObservationSize(const sim::RobotModel& model);
std::vector<std::string> RunObservationNames(const sim::RobotModel& model);

class RunController : public Controller {
 public:
  // With a policy (task run, of this model's sizes) it plays it; without one the action comes
  // from SetAction (naowalk.Env). Throws std::invalid_argument for bad settings or a policy that
  // does not fit the model.
  RunController(const sim::RobotModel& model, const walk::WalkParams& params, const RunSettings& settings,
                std::shared_ptr<const MlpPolicy> policy = nullptr);

  std::vector<double> InitialPose() const override { return stand_; }
  void Reset() override;
  void Tick(const sim::SensorReadings& sensors, const StepCommand& command, ControllerOutput& out) override;
  ServoSettings servo() const override { return {settings_.servo_kp_per_s, true}; }

  // The next tick's action (action_size() numbers); not used with a policy.
  void SetAction(const float* action);
  // The observation of `sensors` at the next tick's time. No allocation.
  void WriteObservation(const sim::SensorReadings& sensors, float* obs) const;

  int observation_size() const { return observation_size_; }
  int action_size() const { return static_cast<int>(action_joint_.size()); }
  const std::vector<int>& action_joints() const { return action_joint_; }
  const std::vector<double>& joint_lower_rad() const { return lower_rad_; }
  const std::vector<double>& joint_upper_rad() const { return upper_rad_; }
  const RunSettings& settings() const { return settings_; }
  // The action of the last tick, clamped and smoothed (for the effort term).
  const std::vector<double>& smoothed_action() const { return smoothed_; }
  // primitive 1: the step primitive's joint targets at time t (s), without the ramp; into q
  // (actuated joints, model order; the joints it does not move keep their value). No allocation.
  void StepPrimitive(double t, std::vector<double>& q) const;

 private:
  RunSettings settings_;
  std::shared_ptr<const MlpPolicy> policy_;
  std::vector<double> stand_, lower_rad_, upper_rad_, smoothed_;
  std::vector<int> action_joint_;
  walk::LegGeometry geometry_;
  std::array<std::array<int, 6>, 2> leg_index_{};  // [left, right] leg joints, LegAngles order
  std::array<int, 2> shoulder_pitch_index_{};      // [left, right]
  std::vector<double> primitive_q_;
  int observation_size_ = 0;
  long tick_ = 0;
  std::vector<float> observation_, action_;
  MlpWorkspace workspace_;
};

}  // namespace naowalk::loop
