// A learning environment around one simulated Nao: the task logic (action -> joint targets,
// observation, reward, termination) in C++, so that the Python layer above it stays thin.
//
// Tasks (kTask*), both in the default SimSpark timing with the agent-side servo:
//   walk-residual  the paper's engine (loop::PaperWalkController) walks the scenario's command;
//                  the action a in [-1, 1]^k is a bounded residual (TaskSettings::residual):
//                    joints       residual_scale_rad * a is added to the engine's joint targets
//                                 before the agent-side servo turns them into joint velocities;
//                    step         (step_scale_x_m, step_scale_y_m, step_scale_theta_rad) * a is
//                                 added to the step command (step_x_m, step_y_m, step_theta_rad)
//                                 the engine gets each tick while the scenario walks; the engine
//                                 reads it when a step starts and clamps it to its step limits;
//                    step+joints  both: the 3 step components first, then the joints.
//                  With a step residual the observation ends with the engine's planned heading
//                  (rad) and lateral offset (m) since the start (its odometry), so that a policy
//                  can see and undo what its turn and sideways offsets did.
//   push-residual  walk-residual with a push in every episode: at a time drawn in
//                  [push_earliest_s, push_latest_s], for push_duration_s, a horizontal force on
//                  the torso whose impulse is drawn in [push_min_ns, push_max_ns] N s and whose
//                  direction is drawn in [0, 360) deg of the field frame (or in
//                  push_direction_deg +- push_direction_spread_deg), all from the episode
//                  seed. The observation does not show the push: the policy must feel it.
//   walk-direct    the action is the joint targets themselves (rad, within the joint limits).
//   run            loop::RunController (tools/loop/run_task.h): from the stand pose, the action in
//                  [-1, 1]^k moves the k arm and leg joints from it on a clock; the observation
//                  is what an agent perceives (no ground truth) and the clock. Its settings are
//                  TaskSettings::run, by the one table loop::RunSettingTable().
//
// Reward per 0.02 s step: forward torso velocity (m/s, along field x)
//   - effort_weight * effort - fall_penalty if the robot fell in this step, where effort is
//   mean(a^2) for walk-residual and run and mean((v / v_limit)^2) of the sent joint velocities for
//   walk-direct; - tilt_weight * tilt^2 - angular_rate_weight * (w_x^2 + w_y^2), the torso's
//   tilt from upright (rad) and roll and pitch rate (rad/s) in the ground truth (0 by default).
//   An episode terminates when the robot falls (or the world dies) and is truncated after
//   episode_seconds.
//
// Step() never throws, prints or allocates; CheckAction() is the border that rejects bad input
// before anything changes.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/world.h"
#include "tools/loop/episode.h"
#include "tools/loop/paper_controller.h"
#include "tools/loop/run_task.h"
#include "tools/loop/scenario.h"

namespace naowalk::envs {

enum class Task { kWalkResidual, kWalkDirect, kPushResidual, kRun };
// The tasks whose action is a residual on the paper's engine (walk-residual, push-residual).
inline bool IsResidual(Task task) { return task == Task::kWalkResidual || task == Task::kPushResidual; }
// What a walk-residual action moves (see the file comment).
enum class Residual { kJoints, kStep, kStepAndJoints };
// "walk-residual", "push-residual", "walk-direct" or "run"; throws std::invalid_argument naming the
// known tasks.
Task ParseTask(const std::string& name);
const char* ToString(Task task);
// "joints", "step" or "step+joints"; throws std::invalid_argument naming the known ones.
Residual ParseResidual(const std::string& name);
const char* ToString(Residual residual);

// Reward and episode settings, with why and a safe range.
struct TaskSettings {
  Task task = Task::kWalkResidual;
  // Episode length (s); the forward scenario lasts 10 s. Shorter episodes learn faster.
  double episode_seconds = 10.0;
  // walk-residual: what the action moves.
  Residual residual = Residual::kJoints;
  // walk-residual with a step residual: largest offset an action of +-1 adds to the step
  // command (m, m, rad; the forward command is 0.1 m, 0, 0). 0 to 0.1 m and 0 to 0.5 rad.
  double step_scale_x_m = 0.03;
  double step_scale_y_m = 0.03;
  double step_scale_theta_rad = 0.1;
  // walk-residual: largest offset (rad) an action of +-1 adds to a joint target. Larger lets the
  // policy change the gait more and fall more easily; 0.02 to 0.2.
  double residual_scale_rad = 0.05;
  // Weight of the effort term against the forward velocity (m/s); 0 to 1.
  double effort_weight = 0.05;
  // Subtracted once when the robot falls; ~ the reward of a few seconds of walking, 0 to 100.
  double fall_penalty = 5.0;
  // Dense balance terms (ground truth, not in the observation): the torso's squared tilt from
  // upright (rad^2) and squared roll and pitch rate (rad^2/s^2). Each 0 to 100; 0 leaves them out.
  double tilt_weight = 0.0;
  double angular_rate_weight = 0.0;
  // walk-residual with a joint residual: the joints the action moves, in action order (empty:
  // every actuated joint, model order). Fewer joints explore less and learn faster.
  std::vector<std::string> residual_joints;
  // push-residual: the push's impulse (N s, 0 to 20), its window of start times (s, inside the
  // episode) and its duration (s, 0.02 to 1). naowalk push's table measures 1.2-3.2 N s.
  double push_min_ns = 0.5;
  double push_max_ns = 4.0;
  double push_earliest_s = 2.0;
  double push_latest_s = 5.0;
  double push_duration_s = 0.1;
  // push-residual: the push's direction (deg, field frame: 0 pushes along +x, 90 along +y),
  // drawn in push_direction_deg +- push_direction_spread_deg; a spread of 180 (the default) is
  // any direction. So a trainer can give each side pushes of its own size.
  double push_direction_deg = 0.0;
  double push_direction_spread_deg = 180.0;
  // run: the clock, the action's scale and smoothing and the servo (loop::RunSettingTable()).
  loop::RunSettings run;
};

// Everything a WalkEnv needs, loaded and validated by the caller (the Python module).
struct EnvSpec {
  std::shared_ptr<const sim::RobotModel> model;
  sim::WorldConfig world;
  loop::Scenario scenario;  // start pose, beam noise and the engine's command ("params" steps
                            // from `params`: WalkEnv keeps it resolved)
  walk::WalkParams params;  // the paper's engine and the agent-side servo
  TaskSettings settings;
};

// What one Step() reports (the observation goes into the caller's buffer).
struct StepResult {
  double reward = 0.0;
  bool terminated = false;  // fell, or the world died
  bool truncated = false;   // episode_seconds reached
  sim::StepStatus status = sim::StepStatus::kOk;
};

class WalkEnv {
 public:
  // Throws std::invalid_argument for bad settings or a model without the Nao joints.
  explicit WalkEnv(const EnvSpec& spec);
  WalkEnv(const WalkEnv&) = delete;  // its episode refers to its own members
  WalkEnv& operator=(const WalkEnv&) = delete;

  int observation_size() const { return observation_size_; }
  int action_size() const { return action_size_; }
  // Actuated joint index of each action component (-1 for a step component).
  const std::vector<int>& action_joints() const { return action_joint_; }
  // Name of each action component: step_x_m, step_y_m, step_theta_rad or the joint's name.
  const std::vector<std::string>& action_names() const { return action_names_; }
  // Bounds of each action component: [-1, 1] (residual) or the joint limits (rad, direct).
  const std::vector<float>& action_low() const { return action_low_; }
  const std::vector<float>& action_high() const { return action_high_; }
  // Names of the observation components, in order (for documentation and debugging).
  std::vector<std::string> ObservationNames() const;

  // Starts an episode and writes its first observation into obs[0, observation_size()). Every
  // random draw of the episode (sensor noise, beam noise) comes from its episode seed: `seed`
  // when given (which also restarts this environment's seed stream there), else the stream's
  // next value (SplitMix64), as Gymnasium's reset(seed=None) continues the generator.
  // Rebuilds the world when the seed changes (allocates; not in the tick).
  void Reset(std::optional<uint64_t> seed, float* obs);

  // Throws std::invalid_argument naming the first non-finite component (size is checked by
  // the caller, which knows the array's shape).
  void CheckAction(const float* action) const;
  // One 0.02 s tick with an action that passed CheckAction. Writes the next observation.
  // Never throws, prints or allocates. After an episode ended, Reset() must come first:
  // until then it returns terminated/truncated again without stepping.
  StepResult Step(const float* action, float* obs);

  bool episode_over() const { return episode_over_; }
  int tick() const { return tick_; }
  // push-residual: this episode's push (empty for the other tasks).
  const std::vector<loop::Push>& pushes() const { return spec_.scenario.pushes; }
  uint64_t episode_seed() const { return episode_seed_; }
  // The episode ended in a fall: the world's, or a world that died (non-finite, an ODE error).
  bool fell() const { return fell_; }
  double episode_return() const { return episode_return_; }
  // Torso x displacement since the episode's start (m), up to the fall if it fell.
  double distance_x_m() const { return distance_x_m_; }
  const sim::World& world() const { return *backend_.world(); }
  const loop::ControllerOutput& controller_output() const { return out_; }
  const EnvSpec& spec() const { return spec_; }

 private:
  void WriteObservation(float* obs) const;
  // The dense balance terms of the reward (tilt_weight, angular_rate_weight).
  double BalanceCost(const sim::GroundTruth& truth) const;
  void DrawPush(uint64_t episode_seed);

  EnvSpec spec_;
  int joint_count_ = 0;
  int action_size_ = 0;
  std::vector<int> action_joint_;  // action component -> actuated joint (-1: step component)
  std::vector<std::string> action_names_;
  int step_actions_ = 0;  // 3 with a step residual (the first components), else 0
  int observation_size_ = 0;
  long episode_ticks_ = 0;
  std::vector<float> action_low_, action_high_;
  std::vector<double> joint_lower_rad_, joint_upper_rad_, velocity_limit_radps_;
  loop::WorldBackend backend_;
  loop::PaperWalkController controller_;
  loop::RunController run_controller_;  // the run task's action and observation
  loop::Episode episode_;               // the loop: world, beam noise, servo stage, pushes
  loop::ControllerOutput out_;          // the engine's reply, before the residual's offsets
  uint64_t seed_stream_ = 0;
  uint64_t episode_seed_ = 0;
  int tick_ = 0;
  bool episode_over_ = true;
  bool fell_ = false;
  double x_previous_m_ = 0.0, x_start_m_ = 0.0;
  double distance_x_m_ = 0.0;
  double episode_return_ = 0.0;
};

// SplitMix64: the next seed of a per-environment seed stream (state advances).
uint64_t NextSeed(uint64_t& state);

}  // namespace naowalk::envs
