// A learned residual on the paper's engine, played from a policy file (mlp_policy.h): what
// naowalk's residual learning tasks (tools/python/walk_env.h) train, as a loop::Controller for
// naowalk walk, push, agent and tune (--policy) and Python (policy=). Each tick: the task's
// observation (residual_observation.h) from the perception and the engine's last tick, the
// policy's action clamped to [-1, 1], its step part added to the walking command before the
// engine ticks, its joint part added to the engine's targets (clamped to the joint limits).
// A gated policy acts only for gate_hold_s from each tick whose gyro roll or pitch rate exceeds
// the policy's threshold; in between the engine walks alone, bit for bit.
// With the same episode seed it walks bit for bit what the environment walks with that policy.
#pragma once

#include <memory>
#include <vector>

#include "tools/loop/controller.h"
#include "tools/loop/mlp_policy.h"
#include "tools/loop/paper_controller.h"

namespace naowalk::loop {

class ResidualPolicyController : public Controller {
 public:
  // Throws std::invalid_argument when the policy does not fit the model (observation or action
  // size, an unknown residual joint).
  ResidualPolicyController(const sim::RobotModel& model, const walk::WalkParams& params,
                           std::shared_ptr<const MlpPolicy> policy);

  std::vector<double> InitialPose() const override { return engine_.InitialPose(); }
  void Reset() override;
  void Tick(const sim::SensorReadings& sensors, const StepCommand& command, ControllerOutput& out) override;
  ServoSettings servo() const override { return engine_.servo(); }

 private:
  PaperWalkController engine_;
  std::shared_ptr<const MlpPolicy> policy_;
  walk::WalkParams params_;
  bool step_part_ = false;
  std::vector<int> action_joint_;  // per action component after the step part: actuated joint
  std::vector<double> lower_rad_, upper_rad_;
  long episode_ticks_ = 1;
  int tick_ = 0;
  int gyro_index_ = 0;            // the observation's gyro x (roll rate); y follows
  long gate_hold_ticks_ = 0;      // ticks the gate stays open once a rate exceeds its threshold
  long gate_open_ticks_ = 0;      // ticks it is still open (0: closed)
  std::vector<double> engine_q_;  // the engine's targets of the last tick, before the residual
  std::vector<float> observation_, action_;
  MlpWorkspace workspace_;
};

}  // namespace naowalk::loop
