// The controller interface: the one seam between a walk engine and the robot. A controller
// sees only what the robot's sensors report (sim::SensorReadings) and the scenario's command
// (StepCommand); it returns its joint targets, which the loop's one servo stage
// (servo_stage.h, with the controller's servo() settings) turns into the joint velocities
// SimSpark's effectors take, or, if it says so, the velocities themselves. Ground truth never
// reaches it. The seam names nothing of walk/: the paper's engine (paper_controller.h) is one
// implementation, converting the command to its own; a user's engine is another
// (tools/example_controller/). controller_registry.h names the shipped ones.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sim/world.h"
#include "tools/loop/step_command.h"
#include "walk/pose2d.h"

namespace naowalk::loop {

// The control period: one controller tick, one SimSpark cycle (s); the world's physics step
// (sim::kControlPeriodS, which its configuration checks) and the walk engine's tick.
inline constexpr double kControlPeriodS = sim::kControlPeriodS;

// The loop's servo for a controller's targets (servo_stage.h).
struct ServoSettings {
  double kp_per_s = 40.0;            // velocity per rad of error (1/s)
  bool latency_compensation = true;  // servo from the angle when the velocity will act
};

// What a controller may report for logs and overlays (all optional, world frame of the
// controller's own odometry).
struct ControllerTelemetry {
  const char* phase = "";
  int support_foot = -1;  // 0 left, 1 right, -1 none
  int step_count = 0;
  // The pelvis (hip midpoint, the LIPM's lower-body point; not the whole-body COM): the
  // reference and the estimate, in the controller's odometry frame (m).
  Eigen::Vector3d pelvis_ref = Eigen::Vector3d::Zero();
  Eigen::Vector3d pelvis_est = Eigen::Vector3d::Zero();
  Eigen::Vector2d zmp_ref = Eigen::Vector2d::Zero();
  Eigen::Vector2d zmp_meas = Eigen::Vector2d::Zero();
  // Sole poses on the ground: each foot's (planned) pose and the next foothold.
  geometry::Pose2d left_foot;
  geometry::Pose2d right_foot;
  geometry::Pose2d next_foothold;
  bool fault = false;
};

struct ControllerOutput {
  // Per actuated joint of the model, model order. The targets (rad) go to the loop's servo
  // stage (and feed logs and the in-world servo of Timing::kIdeal). A controller that computes
  // its own joint velocities (rad/s, what SimSpark's effectors take, acting one cycle later)
  // fills joint_velocity_radps and sets sends_velocities; the servo stage then passes them
  // through within the joints' limits.
  std::vector<double> q_target;
  std::vector<double> joint_velocity_radps;
  bool sends_velocities = false;
  ControllerTelemetry telemetry;
};

class Controller {
 public:
  virtual ~Controller() = default;
  // Joint angles to beam the robot to before the first tick (per actuated joint, rad).
  virtual std::vector<double> InitialPose() const = 0;
  // Back to the state of a fresh controller.
  virtual void Reset() = 0;
  // One 0.02 s tick. `out`'s vectors arrive sized for the model; the call must not allocate.
  virtual void Tick(const sim::SensorReadings& sensors, const StepCommand& command, ControllerOutput& out) = 0;
  // The settings of the servo the loop runs on this controller's targets.
  virtual ServoSettings servo() const { return {}; }
};

}  // namespace naowalk::loop
