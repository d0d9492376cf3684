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
#include "tools/loop/scenario.h"

namespace naowalk::loop {

// How a run went, scored from ground truth (never seen by the controller).
struct RunSummary {
  std::string scenario;
  uint64_t seed = 0;
  double sim_time_s = 0.0;
  bool fell = false;
  double fall_time_s = -1.0;        // -1 if it did not fall
  double distance_x_m = 0.0;        // torso displacement along the field x axis
  double deviation_y_m = 0.0;       // torso displacement along the field y axis
  double heading_change_rad = 0.0;  // unwrapped torso yaw change (positive = left)
  double mean_speed_x_mps = 0.0;    // distance_x / time walked (until the fall, if any)
  // Along the scenario's objective (Objective): for kPaper and kDirection the displacement
  // along its direction and across it (m), for kTurn the heading turned its way (rad) and the
  // displacement (m); progress_rate is progress / time walked (m/s or rad/s).
  double progress = 0.0;
  double off_course_m = 0.0;
  double progress_rate = 0.0;
  double fitness = 0.0;  // ScenarioFitness (minimised)
  // Torso path summed in the robot's own heading frame, tick by tick: how far it went
  // forward and to its left whatever the turning (the omnidirectional test's "diagonal").
  double body_forward_m = 0.0;
  double body_left_m = 0.0;
  int steps = 0;  // controller's step count
  sim::StepStatus final_status = sim::StepStatus::kOk;
  bool controller_fault = false;  // the controller reported invalid input at least once
  uint64_t trajectory_hash = 0;
};

// Everything a logger or renderer may look at after a tick, whoever simulates the robot: the
// perception made after the tick's step, the ground truth, the command and the controller's
// reply. For naowalk's world the truth is exact; an agent playing a server fills it from what
// the server tells it (tools/agent/agent_run.h). `world` is the in-process world, if any.
struct TickView {
  int tick = 0;
  double time_s = 0.0;  // of the perception below: the step's end
  const sim::SensorReadings& sensors;
  const sim::GroundTruth& truth;
  const StepCommand& command;
  const ControllerOutput& output;
  const sim::World* world = nullptr;
};

struct RunOptions {
  uint64_t seed = 1;
  double seconds = -1.0;                         // < 0: the scenario's duration
  bool stop_on_fall = true;                      // the GA's early stop; a fall is final anyway
  double settle_after_fall_s = 0.0;              // keep simulating this long after a fall (videos)
  std::function<void(const TickView&)> on_tick;  // called after every step (logs, video)
};

class ClosedLoop {
 public:
  // The world is built once and re-beamed for every Run(), so an optimiser reuses it.
  ClosedLoop(std::shared_ptr<const sim::RobotModel> model, const sim::WorldConfig& config);

  // Beams the robot to the scenario's start (plus seeded beam noise), resets the controller,
  // and runs. Throws std::invalid_argument naming the scenario if it still has "params" step
  // entries: ResolveParamsSteps gives them their values first.
  RunSummary Run(const Scenario& scenario, Controller& controller, const RunOptions& options);

  sim::World& world() { return *world_; }

 private:
  std::shared_ptr<const sim::RobotModel> model_;
  sim::WorldConfig config_;
  std::unique_ptr<sim::World> world_;
  uint64_t world_seed_ = 0;
  sim::WorldState built_state_;  // world_ as constructed, for a rerun with the same seed
};

// The paper's fitness (minimised): f = -|dX| + |dY| + 100 if the robot fell.
double PaperFitness(const RunSummary& summary);
// Fills mean_speed_x_mps, progress, off_course_m, progress_rate and fitness from the scenario's
// objective and the summary's displacement, heading, duration and fall. The fitness (minimised) is -progress +
// |off_course| + 100 if fallen; for kPaper exactly PaperFitness.
void ScoreObjective(const Scenario& scenario, RunSummary& summary);

}  // namespace naowalk::loop
