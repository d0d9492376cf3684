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

#include "sim/sensor_model.h"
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

}  // namespace naowalk::loop
