// One episode: a scenario walked by a controller on a robot, the loop written once. Every
// front end runs it: `naowalk walk` and the optimiser (ClosedLoop), the learning environments
// (envs::WalkEnv) and `naowalk agent` (a server connection). Each 0.02 s tick:
//
//   sensors --> controller.Tick --> targets --> servo stage --> velocities --+
//      ^          (command of the scenario at the perception's time)          |
//      |                                                                     v
//   backend.Step()  <-- pushes of the scenario (torso force, this step only) <-- backend.Send
//      |
//      +--> ground truth --> metrics: heading unwrap, body-frame odometry, fall, scoring
//
// The robot is a Backend: naowalk's world (WorldBackend, below) or a server connection
// (agent::ServerBackend). The episode draws the beam noise from the seed, resets the
// controller and the servo stage, and scores the run from the backend's ground truth, which
// the controller never sees (closed_loop.h draws the cycle's timing).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/world.h"
#include "tools/loop/controller.h"
#include "tools/loop/scenario.h"
#include "tools/loop/servo_stage.h"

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

// The robot an episode drives, one control period at a time.
class Backend {
 public:
  virtual ~Backend() = default;
  // Places the robot at `beam` (its joints at beam.joint_angle_rad) for an episode of `seed`;
  // `servo` may hold the pose meanwhile (a server's settle). Returns false if the robot could
  // not be had (failed() says why).
  virtual bool Start(uint64_t seed, const sim::BeamPose& beam, ServoStage& servo) = 0;
  // The perception the controller answers next.
  virtual const sim::SensorReadings& sensors() const = 0;
  // The controller's reply and the velocities the servo stage made of it; a server backend may
  // estimate the truth from the reply's telemetry (odometry).
  virtual void Send(const ControllerOutput& out, const std::vector<double>& velocity_radps) = 0;
  // A force on the torso COM (world frame, N) during the next step only. Called only on a
  // backend that can_push(): an episode refuses a scenario with pushes on any other.
  virtual void Push(const Eigen::Vector3d& force_n) = 0;
  // Whether Push() acts (naowalk's world) or cannot (a server takes no forces from its agents).
  virtual bool can_push() const { return false; }
  // What the backend is, for messages: "naowalk's world", "the server HOST:PORT".
  virtual std::string name() const = 0;
  // One cycle: the sent velocities go out, the next perception comes in.
  virtual sim::StepStatus Step() = 0;
  // Ground truth of the last perception (after Send for the first tick, before any Step).
  virtual const sim::GroundTruth& truth() const = 0;
  // The torso's heading (rad) in that truth, for the unwrapped heading change.
  virtual double heading_rad() const = 0;
  virtual bool fallen() const = 0;
  virtual double time_s() const = 0;
  virtual uint64_t trajectory_hash() const = 0;
  // The backend cannot go on (a server went silent); the episode ends without that tick.
  virtual bool failed() const { return false; }
  virtual const sim::World* world() const { return nullptr; }
};

struct EpisodeOptions {
  double seconds = -1.0;                         // < 0: the scenario's duration
  bool stop_on_fall = true;                      // the GA's early stop; a fall is final anyway
  double settle_after_fall_s = 0.0;              // keep simulating this long after a fall (videos)
  std::function<void(const TickView&)> on_tick;  // after every step (logs, video)
};

class Episode {
 public:
  // Throws std::invalid_argument naming the scenario if it still has "params" step entries
  // (ResolveParamsSteps gives them their values first), if it has pushes and the backend cannot
  // push (naming the backend), or if a push's duration is not a whole number of ticks.
  Episode(Backend& backend, const Scenario& scenario, Controller& controller, const sim::RobotModel& model);

  // Draws the beam noise from `seed`, resets the controller and the servo stage and starts the
  // backend at the scenario's start in the controller's initial pose. False if the backend
  // failed. (The servo stage takes the controller's servo() settings when the episode is made.)
  bool Reset(uint64_t seed, const EpisodeOptions& options);

  // One tick in two halves, for callers that change the reply between them (a residual
  // policy): Think asks the controller for its reply to the current perception and command;
  // Act runs the servo stage, the pushes and one backend step, and updates the metrics.
  // Act returns false once the episode is over (duration, fall, dead world, failed backend).
  void Think(const StepCommand& command);
  bool Act();
  // Think on the scenario's command, then Act.
  bool Tick() {
    Think(Command());
    return Act();
  }
  // Runs every tick of the episode.
  RunSummary Run(uint64_t seed, const EpisodeOptions& options);

  // The scenario's command at the current perception's time.
  StepCommand Command() const;
  ControllerOutput& output() { return out_; }
  const std::vector<double>& velocities() const { return velocity_; }
  int tick() const { return static_cast<int>(tick_); }
  bool over() const { return over_; }
  // The status of the last step.
  sim::StepStatus status() const { return summary_.final_status; }
  // The summary so far (final once over()).
  RunSummary Summary() const;

 private:
  Backend& backend_;
  const Scenario& scenario_;
  Controller& controller_;
  ServoStage servo_;
  EpisodeOptions options_;
  ControllerOutput out_;
  std::vector<double> velocity_;
  StepCommand command_;
  long tick_ = 0, ticks_ = 0, settle_ticks_ = 0, after_fall_ = -1;
  bool over_ = true, have_start_ = false;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero(), previous_position_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d fall_position_ = Eigen::Vector3d::Zero();
  double previous_yaw_ = 0.0, heading_ = 0.0, fall_heading_ = 0.0;
  RunSummary summary_;
};

// naowalk's world as a Backend. The world's sensor noise is seeded when it is built, so a new
// seed builds a new world; the same seed again restores it as it was built (the episode then
// repeats exactly); a world that died (non-finite state or an ODE error) is never reused.
class WorldBackend : public Backend {
 public:
  WorldBackend(std::shared_ptr<const sim::RobotModel> model, const sim::WorldConfig& config);

  bool Start(uint64_t seed, const sim::BeamPose& beam, ServoStage& servo) override;
  const sim::SensorReadings& sensors() const override { return world_->sensors(); }
  void Send(const ControllerOutput& out, const std::vector<double>& velocity_radps) override;
  void Push(const Eigen::Vector3d& force_n) override { world_->ApplyTorsoForce(force_n); }
  bool can_push() const override { return true; }
  std::string name() const override { return "naowalk's world"; }
  sim::StepStatus Step() override;
  const sim::GroundTruth& truth() const override { return truth_; }
  double heading_rad() const override;
  bool fallen() const override { return world_->fallen(); }
  double time_s() const override { return world_->time_s(); }
  uint64_t trajectory_hash() const override { return world_->trajectory_hash(); }
  const sim::World* world() const override { return world_.get(); }

  // The world, built by the first Start() (or BuildWorld()).
  sim::World& mutable_world() { return *world_; }
  // Builds (or restores) the world for `seed` without starting an episode.
  void BuildWorld(uint64_t seed);

 protected:
  // truth() from the world as it is now (a backend that starts the world its own way).
  void RefreshTruth() { truth_ = world_->ground_truth(); }

 private:
  std::shared_ptr<const sim::RobotModel> model_;
  sim::WorldConfig config_;
  std::unique_ptr<sim::World> world_;
  std::optional<uint64_t> world_seed_;
  sim::WorldState built_state_;  // world_ as constructed, for a rerun with the same seed
  sim::GroundTruth truth_;
};

// The paper's fitness (minimised): f = -|dX| + |dY| + 100 if the robot fell.
double PaperFitness(const RunSummary& summary);
// Fills mean_speed_x_mps, progress, off_course_m, progress_rate and fitness from the scenario's
// objective and the summary's displacement, heading, duration and fall. The fitness
// (minimised) is -progress + |off_course| + 100 if fallen; for kPaper exactly PaperFitness.
void ScoreObjective(const Scenario& scenario, RunSummary& summary);

}  // namespace naowalk::loop
