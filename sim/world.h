// A robot from a RobotModel in its own ODE world on a ground plane, stepped one control period
// at a time with SimSpark's physics (see world_config.h). Several worlds may run on several
// threads at once; each owns its ODE world, space and threading implementation, so their
// trajectories do not depend on what else runs.
//
// ODE types stay inside world.cc. Step() never throws or allocates: divergence, ODE's internal
// errors, non-finite state and falls come back as a StepStatus.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "sim/robot_model.h"
#include "sim/scene.h"
#include "sim/world_config.h"

namespace naowalk::sim {

enum class StepStatus {
  kOk,
  kFell,         // torso below the fall height or tilted past the fall limit (sticky)
  kNonFinite,    // a body position or velocity became NaN or Inf: the world is dead
  kOdeError,     // ODE reported an internal error or failed assertion: the world is dead
  kBadCommand,   // a joint command was not finite; the previous command was kept
};
const char* ToString(StepStatus status);

// What the robot's own sensors report, SI units (SimSpark reports degrees; naowalk converts).
struct FootSensor {
  bool in_contact = false;
  Eigen::Vector3d force_F = Eigen::Vector3d::Zero();  // force on the foot, foot link frame, N
  Eigen::Vector3d cop_F = Eigen::Vector3d::Zero();    // centre of pressure, foot link frame, m
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();  // the same in the world frame
  Eigen::Vector3d cop_W = Eigen::Vector3d::Zero();
};

struct SensorReadings {
  double time_s = 0.0;
  std::vector<double> joint_angle_rad;    // per actuated joint, model order
  // Timing::kSimSpark: (this angle - the previous perceived angle) / step, as an agent computes
  // it (SimSpark sends no rates). Timing::kIdeal: the true rate.
  std::vector<double> joint_rate_radps;
  Eigen::Vector3d gyro_T = Eigen::Vector3d::Zero();   // torso angular velocity, torso frame
  // Specific force incl. gravity, torso frame; one cycle older than the rest in kSimSpark.
  Eigen::Vector3d accel_T = Eigen::Vector3d::Zero();
  std::array<FootSensor, 2> feet;                     // [left, right]
};

// Exact state for scoring and logs; never for the controller.
struct GroundTruth {
  double time_s = 0.0;
  Eigen::Isometry3d T_WT = Eigen::Isometry3d::Identity();  // torso link pose
  Eigen::Vector3d v_WT = Eigen::Vector3d::Zero();           // torso COM linear velocity
  Eigen::Vector3d w_WT = Eigen::Vector3d::Zero();           // torso angular velocity
  Eigen::Vector3d p_WCom = Eigen::Vector3d::Zero();         // whole-body COM
  std::array<Eigen::Isometry3d, 2> T_WF{Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
};

// Where Beam() puts the robot: torso at (x, y) with heading yaw, the given joint angles, zero
// velocity. With torso_z < 0 the robot is lowered until its lowest collision shape sits
// `clearance_m` above the ground.
struct BeamPose {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
  std::vector<double> joint_angle_rad;  // per actuated joint; empty = all zero
  double torso_z_m = -1.0;
  double clearance_m = 0.0005;
};

class World {
 public:
  // Builds the bodies, joints and geoms at the model's zero pose, torso at (0, 0) on the ground.
  // `seed` drives the sensor noise. Throws ConfigError or ModelError on bad input (for example
  // missing foot or torso links) and std::runtime_error if ODE reports an error.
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

  const SensorReadings& sensors() const { return sensors_; }
  GroundTruth ground_truth() const;
  SceneSnapshot Snapshot() const;
  const RobotModel& model() const { return *model_; }
  const WorldConfig& config() const { return config_; }
  double time_s() const { return time_s_; }
  bool fallen() const { return fallen_; }
  bool dead() const { return dead_; }
  // FNV-style hash over every body's pose and velocity after each step since construction or
  // the last Beam(): equal hashes mean equal trajectories (bit for bit).
  uint64_t trajectory_hash() const { return hash_; }

 private:
  struct Impl;
  void ReadSensors();
  std::shared_ptr<const RobotModel> model_;
  WorldConfig config_;
  std::unique_ptr<Impl> impl_;
  SensorReadings sensors_;
  double time_s_ = 0.0;
  long step_count_ = 0;  // time_s_ = step_count_ * step_s, without accumulated rounding
  bool fallen_ = false;
  bool dead_ = false;
  uint64_t hash_ = 0;
};

}  // namespace naowalk::sim
