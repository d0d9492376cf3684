// A robot from a RobotModel in its own ODE world on a ground plane, with SimSpark's ball if the
// configuration has it (WorldConfig::ball, off by default), stepped one control period at a time
// with SimSpark's physics (see world_config.h). Several worlds may run on several
// threads at once; each owns its ODE world, space and threading implementation, so their
// trajectories do not depend on what else runs.
//
// ODE types stay inside the world's stages (sim/world_build.cc, world_step.cc, world_state.cc,
// world_hash.cc, ode_errors.cc; their private header sim/world_internal.h); the sensor model is
// sim/sensor_model.h, the beam's geometry sim/beam.h. Step() never throws or allocates: divergence, ODE's internal
// errors, non-finite state and falls come back as a StepStatus.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "sim/beam.h"
#include "sim/robot_model.h"
#include "sim/scene.h"
#include "sim/sensor_model.h"
#include "sim/world_config.h"
#include "sim/world_state.h"

namespace naowalk::sim {

enum class StepStatus {
  kOk,
  kFell,        // torso below the fall height or tilted past the fall limit (sticky)
  kNonFinite,   // a body position or velocity became NaN or Inf: the world is dead
  kOdeError,    // ODE reported an internal error or failed assertion: the world is dead
  kBadCommand,  // a joint command was not finite; the previous command was kept
};
const char* ToString(StepStatus status);

// Exact state for scoring and logs; never for the controller.
struct GroundTruth {
  double time_s = 0.0;
  Eigen::Isometry3d T_WT = Eigen::Isometry3d::Identity();  // torso link pose
  Eigen::Vector3d v_WT = Eigen::Vector3d::Zero();          // torso COM linear velocity
  Eigen::Vector3d w_WT = Eigen::Vector3d::Zero();          // torso angular velocity
  Eigen::Vector3d p_WCom = Eigen::Vector3d::Zero();        // whole-body COM
  std::array<Eigen::Isometry3d, 2> T_WF{Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
};

// The ball's exact state (BallConfig), world frame, SI units.
struct BallState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // centre
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // linear velocity
  Eigen::Vector3d w_W = Eigen::Vector3d::Zero();  // angular velocity
  bool enabled = false;                           // awake, not put to sleep by auto-disable
};

class World {
 public:
  // Builds the bodies, joints and geoms at the model's zero pose, then beams the robot to the
  // default BeamPose (torso at (0, 0), all joints at 0). `seed` drives the sensor noise. Throws
  // ModelError without a model, or when the model lacks the link config.sensors.torso_link or
  // either of config.sensors.foot_links (the message names the link, the key and the model
  // file); ConfigError when ValidateWorldConfig rejects `config`; std::runtime_error if ODE
  // reports an error.
  World(std::shared_ptr<const RobotModel> model, const WorldConfig& config, uint64_t seed = 0);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // What the controller sent in reply to the current perception, per actuated joint (model
  // order). Timing::kSimSpark uses the velocities (rad/s): each first acts in the step after the
  // next one, SimSpark's cycle of latency. Timing::kIdeal's in-world servo uses the target
  // angles (and optional feed-forward velocities; empty = zero) in the next step.
  void SetJointTargets(const std::vector<double>& angle_rad, const std::vector<double>& velocity_radps = {});
  void SetJointVelocityCommands(const std::vector<double>& velocity_radps);
  // An extra force (world frame, N) on the torso COM during the next step only.
  void ApplyTorsoForce(const Eigen::Vector3d& force_W);

  // One control period, one server cycle: the joint commands due now go to the motors, then
  // collisions, drag, ODE step(s), sensors, fall check.
  StepStatus Step();
  // Baseline for benchmarks: collision and one dWorldStep, without drag, servos, sensors,
  // checks or hashing. With `with_contacts` false, dWorldStep alone.
  void StepPhysicsOnly(bool with_contacts = true);

  void Beam(const BeamPose& pose);
  // A server's beam or trainer move (rcssserver3d moves the bodies, not the motors): the torso
  // at (x, y) with heading yaw_rad and at torso_z_m (< 0: the standing height of Beam), the
  // joints where they are, every body at rest, the hinge motors and the commands received and
  // in flight kept. Like Beam, it restarts time and the trajectory hash.
  void Move(double x_m, double y_m, double yaw_rad, double torso_z_m);

  // The self-collision rule (WorldConfig::self_collision_rule), if enabled: whether the game runs
  // (a server's PlayOn or kick-off; false: paused, as in BeforeKickOff, everything thaws and no
  // collision is looked for), whether an actuated joint is frozen now, and the colliding pairs
  // of the last step. A Beam() thaws everything; a Move() does not.
  void SetSelfCollisionRuleActive(bool active);

  // For a server's soccer rules: whether the ball touched any of the robot's geoms in the last
  // step; the robot's extent on the field (its geoms' axis-aligned box in x and y, m); and a
  // soccer rule's move of the robot (SoccerBase::MoveAgent): every body shifted by `d`, at rest,
  // its joints and motors as they are (time and the trajectory hash run on).
  bool ball_touched_robot() const;
  Eigen::AlignedBox2d robot_extent_xy() const;
  void ShiftRobot(const Eigen::Vector3d& d);
  bool joint_frozen(size_t actuated_joint) const;
  int self_collisions() const;

  // The ball (config.ball.enabled): a trainer's (ball (pos X Y Z) (vel VX VY VZ)). The ball's
  // centre goes to `p_W` with linear velocity `v_W` (world frame), no spin and no pending force,
  // awake; the robot, time and the trajectory hash are untouched. Throws std::logic_error in a
  // world without a ball.
  void SetBall(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W);
  bool has_ball() const;
  // The ball's state; all zero in a world without one.
  BallState ball() const;

  // The whole state, bit for bit (sim/world_state.h). Restoring it, into this world or another
  // built from an equal model and configuration, continues exactly as this world would. Throws
  // ModelError when the state is of another model and ConfigError when of another
  // configuration (each naming what differs), std::runtime_error when this world died of an
  // ODE error (its ODE objects cannot step again). ODE's dRand seed is global: QuickStep
  // worlds on several threads share it, so only the default stepper is exact across threads.
  WorldState SaveState() const;
  void RestoreState(const WorldState& state);

  const SensorReadings& sensors() const { return sensor_state_.readings; }
  GroundTruth ground_truth() const;
  // Exact state a server reports or keeps (naowalk serve): the frame of link `link` (model
  // order) in the world, and the true hinge angles per actuated joint (model order, rad) into
  // `angle_rad` (resized). Never for the controller.
  Eigen::Isometry3d link_pose(int link) const;
  void joint_angles(std::vector<double>* angle_rad) const;
  // The robot's shapes, then the ball's sphere (link_name "ball") if there is one.
  SceneSnapshot Snapshot() const;
  const RobotModel& model() const { return *model_; }
  const WorldConfig& config() const { return config_; }
  double time_s() const { return time_s_; }
  bool fallen() const { return fallen_; }
  bool dead() const { return dead_; }
  // FNV-style hash (sim/trajectory_hash.h) over every body's pose and velocity after each step
  // since construction or the last Beam(): equal hashes mean equal trajectories (bit for bit).
  // The ball, when there is one, is the last body.
  uint64_t trajectory_hash() const { return hash_; }

 private:
  struct Impl;  // sim/world_internal.h
  // Step()'s ODE steps, then the sensors; false if ODE reported an error (world_step.cc).
  bool StepPhysics();
  void ReadSensors(double time_s, bool after_beam);
  std::shared_ptr<const RobotModel> model_;
  WorldConfig config_;
  std::unique_ptr<Impl> impl_;
  SensorModelSettings sensor_settings_;
  SensorState sensor_state_;
  std::shared_ptr<const WorldStateOrigin> origin_;
  double time_s_ = 0.0;
  long step_count_ = 0;  // time_s_ = step_count_ * step_s, without accumulated rounding
  bool fallen_ = false;
  bool dead_ = false;
  uint64_t hash_ = 0;
};

}  // namespace naowalk::sim
