#include "tools/python/walk_env.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/format_double.h"
#include "sim/splitmix64.h"
#include "tools/loop/residual_observation.h"

namespace naowalk::envs {
namespace {

// The spec with the scenario's "params" steps resolved from its walk parameters.
EnvSpec Resolved(EnvSpec spec) {
  spec.scenario = loop::ResolveParamsSteps(spec.scenario, spec.params);
  return spec;
}

void CheckRange(const char* name, double value, double low, double high) {
  if (!(value >= low && value <= high))
    throw std::invalid_argument(std::string("naowalk env: ") + name + ": expected a number in [" + std::to_string(low) +
                                ", " + std::to_string(high) + "], got " + std::to_string(value));
}

}  // namespace

uint64_t NextSeed(uint64_t& state) { return sim::NextSplitMix64(state); }

Task ParseTask(const std::string& name) {
  if (name == "walk-residual") return Task::kWalkResidual;
  if (name == "walk-direct") return Task::kWalkDirect;
  if (name == "push-residual") return Task::kPushResidual;
  if (name == "run") return Task::kRun;
  throw std::invalid_argument("naowalk env: task: expected walk-residual, push-residual, walk-direct or run, got \"" +
                              name + "\"");
}

const char* ToString(Task task) {
  switch (task) {
    case Task::kWalkResidual: return "walk-residual";
    case Task::kWalkDirect: return "walk-direct";
    case Task::kPushResidual: return "push-residual";
    case Task::kRun: return "run";
  }
  return "?";
}

Residual ParseResidual(const std::string& name) {
  if (name == "joints") return Residual::kJoints;
  if (name == "step") return Residual::kStep;
  if (name == "step+joints") return Residual::kStepAndJoints;
  throw std::invalid_argument("naowalk env: residual: expected joints, step or step+joints, got \"" + name + "\"");
}

const char* ToString(Residual residual) {
  switch (residual) {
    case Residual::kJoints: return "joints";
    case Residual::kStep: return "step";
    case Residual::kStepAndJoints: return "step+joints";
  }
  return "?";
}

WalkEnv::WalkEnv(const EnvSpec& spec)
    : spec_(Resolved(spec)),
      backend_(spec_.model, spec_.world),
      controller_(*spec_.model, spec_.params),
      run_controller_(*spec_.model, spec_.params, spec_.settings.run),
      episode_(backend_, spec_.scenario,
               spec_.settings.task == Task::kRun ? static_cast<loop::Controller&>(run_controller_) : controller_,
               *spec_.model) {
  const TaskSettings& s = spec_.settings;
  CheckRange("episode_seconds", s.episode_seconds, 0.02, 3600.0);
  CheckRange("residual_scale_rad", s.residual_scale_rad, 0.0, 1.0);
  CheckRange("effort_weight", s.effort_weight, 0.0, 100.0);
  CheckRange("fall_penalty", s.fall_penalty, 0.0, 1e6);
  CheckRange("tilt_weight", s.tilt_weight, 0.0, 100.0);
  CheckRange("angular_rate_weight", s.angular_rate_weight, 0.0, 100.0);
  CheckRange("step_scale_x_m", s.step_scale_x_m, 0.0, 0.1);
  CheckRange("step_scale_y_m", s.step_scale_y_m, 0.0, 0.1);
  CheckRange("step_scale_theta_rad", s.step_scale_theta_rad, 0.0, 0.5);
  if (s.task == Task::kPushResidual) {
    CheckRange("push_min_ns", s.push_min_ns, 0.0, 20.0);
    CheckRange("push_max_ns", s.push_max_ns, s.push_min_ns, 20.0);
    CheckRange("push_duration_s", s.push_duration_s, 0.02, 1.0);
    if (!loop::IsWholeTicks(s.push_duration_s))  // the episode gives a push whole ticks only
      throw std::invalid_argument("naowalk env: push_duration_s: expected " + loop::WholeTicksExpected() + ", got " +
                                  FormatDouble(s.push_duration_s));
    CheckRange("push_direction_deg", s.push_direction_deg, -360.0, 360.0);
    CheckRange("push_direction_spread_deg", s.push_direction_spread_deg, 0.0, 180.0);
    CheckRange("push_earliest_s", s.push_earliest_s, 0.0, s.episode_seconds);
    CheckRange("push_latest_s", s.push_latest_s, s.push_earliest_s, s.episode_seconds - s.push_duration_s);
  }
  const sim::RobotModel& model = *spec_.model;
  const int n = static_cast<int>(model.actuated_joints.size());
  joint_count_ = n;
  if (!IsResidual(s.task) && s.residual != Residual::kJoints)
    throw std::invalid_argument(std::string("naowalk env: residual: expected joints for ") + ToString(s.task) +
                                " (no residual on the engine), got " + ToString(s.residual));
  if (s.residual != Residual::kJoints) {
    step_actions_ = 3;
    action_joint_ = {-1, -1, -1};
    action_names_ = {"step_x_m", "step_y_m", "step_theta_rad"};
  }
  const bool joint_actions = s.residual != Residual::kStep;
  if (!s.residual_joints.empty()) {
    if (!IsResidual(s.task))
      throw std::invalid_argument(std::string("naowalk env: residual_joints: expected none for ") + ToString(s.task) +
                                  " (its action names its own joints), got " +
                                  std::to_string(s.residual_joints.size()));
    if (!joint_actions)
      throw std::invalid_argument(
          "naowalk env: residual_joints: expected none with residual=step (use step+joints), "
          "got " +
          std::to_string(s.residual_joints.size()));
    for (const std::string& name : s.residual_joints) {
      const int i = model.FindActuated(name);
      if (i < 0)
        throw std::invalid_argument("naowalk env: residual_joints: expected actuated joint names of " + model.source +
                                    ", got \"" + name + "\"");
      action_joint_.push_back(i);
    }
  } else if (s.task == Task::kRun) {
    action_joint_ = run_controller_.action_joints();
  } else if (joint_actions) {
    for (int i = 0; i < n; ++i) action_joint_.push_back(i);
  }
  for (size_t k = step_actions_; k < action_joint_.size(); ++k)
    action_names_.push_back(model.joints[model.actuated_joints[action_joint_[k]]].name);
  action_size_ = static_cast<int>(action_joint_.size());
  observation_size_ = s.task == Task::kRun ? run_controller_.observation_size()
                                           : loop::ResidualObservationSize(n, IsResidual(s.task), step_actions_ > 0);
  episode_ticks_ = std::lround(s.episode_seconds / loop::kControlPeriodS);
  loop::ActuatedJointLimits(model, joint_lower_rad_, joint_upper_rad_);
  for (int i = 0; i < n; ++i) {
    const sim::JointSpec& joint = model.joints[model.actuated_joints[i]];
    velocity_limit_radps_.push_back(joint.velocity_limit_radps > 0 ? joint.velocity_limit_radps : 1.0);
  }
  for (int i : action_joint_) {
    const bool unit = s.task != Task::kWalkDirect;  // a residual or the run's [-1, 1]
    action_low_.push_back(unit ? -1.0f : static_cast<float>(joint_lower_rad_[i]));
    action_high_.push_back(unit ? 1.0f : static_cast<float>(joint_upper_rad_[i]));
  }
  // A world from the start, so that world(), render and info work before the first Reset().
  backend_.BuildWorld(0);
  out_.q_target.assign(n, 0.0);
  out_.joint_velocity_radps.assign(n, 0.0);
}

std::vector<std::string> WalkEnv::ObservationNames() const {
  const sim::RobotModel& model = *spec_.model;
  if (spec_.settings.task == Task::kRun) return loop::RunObservationNames(model);
  std::vector<std::string> names;
  for (int j : model.actuated_joints) names.push_back("joint_angle_rad:" + model.joints[j].name);
  for (int j : model.actuated_joints) names.push_back("joint_rate_radps:" + model.joints[j].name);
  for (const char* name : {"gyro_T_radps:x", "gyro_T_radps:y", "gyro_T_radps:z", "accel_T_mps2:x", "accel_T_mps2:y",
                           "accel_T_mps2:z", "foot_contact:left", "foot_contact:right", "foot_force_z_n:left",
                           "foot_force_z_n:right", "gait_clock:sin", "gait_clock:cos", "episode_time_fraction"})
    names.push_back(name);
  if (IsResidual(spec_.settings.task)) {
    for (int j : model.actuated_joints) names.push_back("engine_target_rad:" + model.joints[j].name);
    for (const char* name : {"engine_phase:idle", "engine_phase:init", "engine_phase:ss", "engine_phase:ds",
                             "engine_support_foot", "engine_phase_time_fraction"})
      names.push_back(name);
  }
  if (step_actions_ > 0)
    for (const char* name : {"engine_heading_rad", "engine_lateral_m"}) names.push_back(name);
  return names;
}

void WalkEnv::Reset(std::optional<uint64_t> seed, float* obs) {
  if (seed) seed_stream_ = *seed;
  const uint64_t episode_seed = seed ? *seed : NextSeed(seed_stream_);
  episode_seed_ = episode_seed;
  // The episode rebuilds the world for a new seed (restores it for the same one), draws the
  // beam noise, resets the engine and the servo stage and beams the robot.
  if (spec_.settings.task == Task::kPushResidual) DrawPush(episode_seed);
  loop::EpisodeOptions options;
  options.seconds = spec_.settings.episode_seconds;
  episode_.Reset(episode_seed, options);
  out_ = episode_.output();
  x_start_m_ = x_previous_m_ = backend_.truth().T_WT.translation().x();
  distance_x_m_ = 0.0;
  episode_return_ = 0.0;
  tick_ = 0;
  fell_ = false;
  episode_over_ = false;
  // The engine ticks inside Step(), on the perception the policy saw (as in the closed loop);
  // until then its targets are the stand pose.
  WriteObservation(obs);
}

// The episode's push, from a stream of its own (the seed's beam and sensor noise are unchanged).
void WalkEnv::DrawPush(uint64_t episode_seed) {
  const TaskSettings& s = spec_.settings;
  uint64_t rng = episode_seed ^ 0x5055534850555348ull;  // "PUSHPUSH"
  auto uniform = [&rng](double low, double high) { return low + (high - low) * sim::UniformFromSplitMix64(rng); };
  loop::Push push;
  // At a tick, so the push spans whole steps.
  push.at_s = std::round(uniform(s.push_earliest_s, s.push_latest_s) / loop::kControlPeriodS) * loop::kControlPeriodS;
  push.duration_s = s.push_duration_s;
  const double impulse_ns = uniform(s.push_min_ns, s.push_max_ns);
  const double spread_rad = s.push_direction_spread_deg * M_PI / 180.0;
  const double direction_rad = s.push_direction_spread_deg >= 180.0
                                   ? uniform(0.0, 2.0 * M_PI)  // any direction (the default, as before)
                                   : s.push_direction_deg * M_PI / 180.0 + uniform(-spread_rad, spread_rad);
  push.force_n = impulse_ns / s.push_duration_s * Eigen::Vector3d(std::cos(direction_rad), std::sin(direction_rad), 0);
  spec_.scenario.pushes.assign(1, push);
}

void WalkEnv::CheckAction(const float* action) const {
  for (int i = 0; i < action_size_; ++i)
    if (!std::isfinite(action[i]))
      throw std::invalid_argument("naowalk env: action[" + std::to_string(i) + "] (" + action_names_[i] +
                                  "): expected a finite number, got " + std::to_string(action[i]));
}

StepResult WalkEnv::Step(const float* action, float* obs) {
  StepResult result;
  if (episode_over_) {
    result.terminated = fell_;
    result.truncated = !fell_;
    WriteObservation(obs);
    return result;
  }
  const double step_s = loop::kControlPeriodS;
  double effort = 0.0;
  std::vector<double>& q_target = episode_.output().q_target;  // what goes to the servo stage
  if (spec_.settings.task == Task::kRun) {
    run_controller_.SetAction(action);
    episode_.Think(episode_.Command());
    const std::vector<double>& a = run_controller_.smoothed_action();
    for (double v : a) effort += v * v / static_cast<double>(a.size());
    for (int i = 0; i < joint_count_; ++i) out_.q_target[i] = q_target[i];
  } else if (IsResidual(spec_.settings.task)) {
    const TaskSettings& s = spec_.settings;
    loop::StepCommand command = episode_.Command();
    if (step_actions_ > 0)
      loop::AddStepResidual(action, s.step_scale_x_m, s.step_scale_y_m, s.step_scale_theta_rad, command, effort);
    episode_.Think(command);
    const loop::ControllerOutput& engine = episode_.output();
    for (int i = 0; i < joint_count_; ++i) out_.q_target[i] = engine.q_target[i];
    out_.telemetry = engine.telemetry;
    loop::AddJointResidual(action + step_actions_, action_joint_.data() + step_actions_, action_size_ - step_actions_,
                           s.residual_scale_rad, out_.q_target, joint_lower_rad_, joint_upper_rad_, q_target, effort);
    effort /= action_size_;
  } else {
    for (int i = 0; i < action_size_; ++i)
      q_target[i] = std::clamp(static_cast<double>(action[i]), joint_lower_rad_[i], joint_upper_rad_[i]);
  }
  episode_.Act();  // the servo stage, the scenario's pushes, one step
  result.status = episode_.status();
  ++tick_;
  if (spec_.settings.task == Task::kWalkDirect)
    for (int i = 0; i < joint_count_; ++i) {
      const double v = episode_.velocities()[i] / velocity_limit_radps_[i];
      effort += v * v / joint_count_;
    }

  const double x = backend_.truth().T_WT.translation().x();
  const bool dead = result.status == sim::StepStatus::kNonFinite || result.status == sim::StepStatus::kOdeError;
  fell_ = backend_.fallen() || dead;
  const double dx = dead ? 0.0 : x - x_previous_m_;
  x_previous_m_ = dead ? x_previous_m_ : x;
  distance_x_m_ += dx;
  result.reward = dx / step_s - spec_.settings.effort_weight * effort - (fell_ ? spec_.settings.fall_penalty : 0.0);
  if (!dead) result.reward -= BalanceCost(backend_.truth());
  result.terminated = fell_;
  result.truncated = !fell_ && tick_ >= episode_ticks_;
  episode_over_ = result.terminated || result.truncated;
  episode_return_ += result.reward;
  WriteObservation(obs);
  return result;
}

double WalkEnv::BalanceCost(const sim::GroundTruth& truth) const {
  const TaskSettings& s = spec_.settings;
  if (s.tilt_weight == 0.0 && s.angular_rate_weight == 0.0) return 0.0;  // the reward bit for bit as before
  const Eigen::Vector3d up_T = truth.T_WT.linear().col(2);
  const double tilt_rad = std::acos(std::clamp(up_T.z(), -1.0, 1.0));
  const Eigen::Vector3d& w = truth.w_WT;
  return s.tilt_weight * tilt_rad * tilt_rad + s.angular_rate_weight * (w.x() * w.x() + w.y() * w.y());
}

void WalkEnv::WriteObservation(float* obs) const {
  if (spec_.settings.task == Task::kRun) {
    run_controller_.WriteObservation(backend_.sensors(), obs);
    return;
  }
  loop::ResidualObservationInput in;
  in.sensors = &backend_.sensors();
  in.engine = &controller_.last_output();
  in.engine_q_target = &out_.q_target;
  in.params = &spec_.params;
  in.tick = tick_;
  in.episode_ticks = episode_ticks_;
  in.engine_part = IsResidual(spec_.settings.task);
  in.step_part = step_actions_ > 0;
  loop::WriteResidualObservation(in, obs);
}

}  // namespace naowalk::envs
