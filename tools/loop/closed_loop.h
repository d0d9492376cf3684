// The closed loop: each 0.02 s the controller reads the sensors and the scenario's command,
// its joint commands go to the world, and the world steps. One thread, no socket, no clock.
//
// The cycle, in SimSpark's timing (sim::Timing::kSimSpark, the default). P_n is the perception
// of the state after n steps; A_n is the controller's reply to it (joint velocities):
//
//   tick n:  controller(P_n) -> A_n      world.Step(): motors <- A_{n-1}, ODE step -> P_{n+1}
//   tick n+1: controller(P_{n+1}) -> A_{n+1}  world.Step(): motors <- A_n, ODE step -> P_{n+2}
//
//   so A_n first acts in the step that P_{n+2} reports: the server applies the actions it has
//   received, sends the perception it made at the end of the previous cycle, steps, and makes
//   the next one, while the agent is still answering the perception before. The accelerometer
//   in P_n is the one SimSpark computed before step n, from the states after n-1 and n-2.
//
// In Timing::kIdeal (not SimSpark) the world's own servo acts on A_n's joint targets in the
// step that P_{n+1} reports, from the true angle.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>

#include "sim/world.h"
#include "tools/loop/controller.h"
#include "tools/loop/episode.h"
#include "tools/loop/scenario.h"

namespace naowalk::loop {

struct RunOptions {
  uint64_t seed = 1;
  double seconds = -1.0;                         // < 0: the scenario's duration
  bool stop_on_fall = true;                      // the GA's early stop; a fall is final anyway
  double settle_after_fall_s = 0.0;              // keep simulating this long after a fall (videos)
  std::function<void(const TickView&)> on_tick;  // called after every step (logs, video)
};

// naowalk's world walking scenarios: one Episode (episode.h) over a WorldBackend that keeps its
// world between runs (rebuilt for a new seed, restored for the same one), so an optimiser
// reuses it.
class ClosedLoop {
 public:
  ClosedLoop(std::shared_ptr<const sim::RobotModel> model, const sim::WorldConfig& config);
  // The same over another start of naowalk's world (agent::AgentStartBackend: as an agent's
  // session on a server starts).
  ClosedLoop(std::shared_ptr<const sim::RobotModel> model, std::unique_ptr<WorldBackend> backend);

  // Beams the robot to the scenario's start (plus seeded beam noise), resets the controller,
  // and runs. Throws std::invalid_argument naming the scenario if it still has "params" step
  // entries: ResolveParamsSteps gives them their values first.
  RunSummary Run(const Scenario& scenario, Controller& controller, const RunOptions& options);

  // The world of the last run (built by the first).
  sim::World& world() { return backend_->mutable_world(); }

 private:
  std::shared_ptr<const sim::RobotModel> model_;
  std::unique_ptr<WorldBackend> backend_;
};

}  // namespace naowalk::loop
