// The observation of the residual learning tasks (walk-residual, push-residual), written once
// for the environments that train a policy (tools/python/walk_env.h) and for the controller that
// plays one (residual_policy_controller.h), so that a policy sees in naowalk walk, naowalk push,
// naowalk agent and naowalk tune exactly what it saw while it learned.
//
// In order: joint angles (n), joint rates (n), gyro (3), accelerometer (3), foot contacts (2)
// and forces (2), a gait clock at two single supports' period (sin, cos), the episode time
// fraction; for the residual tasks the engine's joint targets (n), its phase one-hot (idle, init,
// single, double support), support foot (+1 left, -1 right, 0 otherwise) and phase time over
// T_ss; with a step residual also the engine's planned heading (rad) and lateral offset (m)
// since the start. Non-finite values are written as 0.
#pragma once

#include <vector>

#include "sim/robot_model.h"
#include "sim/sensor_model.h"
#include "tools/loop/step_command.h"
#include "walk/engine.h"
#include "walk/walk_params.h"

namespace naowalk::loop {

struct ResidualObservationInput {
  const sim::SensorReadings* sensors = nullptr;
  const walk::EngineOutput* engine = nullptr;            // the engine's last output
  const std::vector<double>* engine_q_target = nullptr;  // its joint targets, before any residual
  const walk::WalkParams* params = nullptr;
  int tick = 0;             // ticks since the episode's start (0: the engine has not ticked)
  long episode_ticks = 1;   // the episode's length in ticks
  bool engine_part = true;  // the residual tasks' engine features
  bool step_part = false;   // a step residual's odometry features
};

int ResidualObservationSize(int joints, bool engine_part, bool step_part);
// Writes ResidualObservationSize(...) floats. No allocation.
void WriteResidualObservation(const ResidualObservationInput& in, float* obs);

// Each actuated joint's limits (rad, model order) that a learned action is clamped to: a hinge's
// own, +-pi for a joint without limits. The tasks and their players all take them from here.
void ActuatedJointLimits(const sim::RobotModel& model, std::vector<double>& lower_rad, std::vector<double>& upper_rad);

// How an action acts, for the environment and the controller alike. Each component is clamped
// to [-1, 1] first; both add each clamped component's square to `effort` in order (the effort).
// The step part, action[0..3): scale * a added to a walking command (a stop stays a stop).
void AddStepResidual(const float* action, double scale_x_m, double scale_y_m, double scale_theta_rad,
                     StepCommand& command, double& effort);
// The joint part: for k < count and j = joints[k], q_target[j] = engine_q[j] + scale_rad *
// action[k], clamped to [lower_rad[j], upper_rad[j]]. No allocation.
void AddJointResidual(const float* action, const int* joints, int count, double scale_rad,
                      const std::vector<double>& engine_q, const std::vector<double>& lower_rad,
                      const std::vector<double>& upper_rad, std::vector<double>& q_target, double& effort);

}  // namespace naowalk::loop
