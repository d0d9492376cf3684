// sim::World's private parts, shared by its stages (MuJoCo-like, one file per stage):
//   world_build.cc  the constructor: ODE world and spaces, bodies, joints and geoms from the model
//   world_step.cc   Step(): motor commands (SimSpark's or the ideal servo), contacts, drag,
//                   auto-disable, ODE step(s), sensors, divergence and fall checks
//   world_state.cc  Beam(), SaveState()/RestoreState() with the quaternion search, ground truth
//                   and scene snapshot
//   world_hash.cc   the trajectory hash, the model fingerprint and the state origin check
//   ode_errors.cc   ODE's error, debug and message handlers
// ODE's headers are included here and in those files only. Not installed: the root
// CMakeLists.txt leaves every *_internal.h out of the installed headers.
#pragma once

#include <ode/ode.h>

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "sim/robot_model.h"
#include "sim/self_collision_rule.h"
#include "sim/sensor_model.h"
#include "sim/world.h"
#include "sim/world_config.h"
#include "sim/world_state.h"

namespace naowalk::sim {
namespace internal {

// ode_errors.cc. ODE calls its handlers on internal errors and failed assertions; by default it
// aborts the process. They throw an OdeFailure instead, which the world turns into a
// std::runtime_error at construction and restore, and into kOdeError in Step().
struct OdeFailure {
  char message[256];
};
// Initialises ODE and installs the handlers once per process, and ODE's per-thread data once
// per calling thread.
void InitOdeOnce();
// Keeps a threading object that an OdeFailure in a threaded step left unfreeable (freeing it
// fails an ODE assertion inside a destructor) reachable until the process exits.
void KeepUntilExit(dThreadingImplementationID threading);

// ODE's 3x4 rotation matrices and 3-vectors from and to Eigen.
inline void ToOde(const Eigen::Matrix3d& R, dMatrix3 out) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[r * 4 + c] = R(r, c);
    out[r * 4 + 3] = 0;
  }
}

inline Eigen::Matrix3d FromOde(const dReal* R) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = R[r * 4 + c];
  return m;
}

inline Eigen::Vector3d Vec(const dReal* v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

// world_hash.cc.
// The trajectory hash folded on over every body's position, quaternion, linear and angular
// velocity (in that order, bodies in model order), and whether any of them is non-finite or a
// velocity faster than a blown-up world's.
struct BodyStateHash {
  uint64_t hash = 0;
  bool diverged = false;
};
BodyStateHash HashBodyStates(uint64_t h, const std::vector<dBodyID>& bodies);
// The same fold over one more body (the ball), continuing `h`.
BodyStateHash HashBodyState(const BodyStateHash& h, dBodyID body);
// What the states of a world of `model` and `config` belong to: names, sizes, the model's
// fingerprint (every link, shape, joint and limit) and the configuration's YAML.
std::shared_ptr<const WorldStateOrigin> MakeStateOrigin(const RobotModel& model, const WorldConfig& config);
// Throws std::invalid_argument without an origin, ModelError when `theirs` is of another model
// and ConfigError when of another configuration, naming what differs (World::RestoreState).
void CheckStateOrigin(const WorldStateOrigin& mine, const std::shared_ptr<const WorldStateOrigin>& theirs);

}  // namespace internal

// The ODE side of a World. Each stage's methods are defined in that stage's file (above).
struct World::Impl {
  dWorldID world = nullptr;
  dSpaceID space = nullptr;        // top-level space: the ground plane
  dSpaceID robot_space = nullptr;  // the robot's geoms
  dGeomID ground = nullptr;
  dJointGroupID contacts = nullptr;
  // The ball (config.ball.enabled; else both null): its body and sphere, in `space`.
  dBodyID ball = nullptr;
  dGeomID ball_geom = nullptr;
  dThreadingImplementationID threading = nullptr;
  bool ode_failed = false;  // ODE raised an error inside a step (see ~World)

  std::vector<dBodyID> bodies;   // per link
  std::vector<dJointID> joints;  // per model joint
  // Ideal timing: the in-world servo's targets. SimSpark timing: the velocities received this
  // cycle (velocity_command) and those received one cycle earlier, which act in this step.
  std::vector<double> target_angle, target_velocity, velocity_command, velocity_in_flight;
  Eigen::Vector3d extra_torso_force = Eigen::Vector3d::Zero();
  int torso_link = 0;
  std::array<int, 2> foot_link{-1, -1};
  std::vector<int> foot_of_link;  // per link: 0 left, 1 right, -1 none
  std::vector<dGeomID> geoms;     // the robot's geoms; each one's data is its index

  // SimSpark's auto-disable, done here rather than by ODE so that its countdowns can be saved:
  // ODE's own (dInternalHandleAutoDisabling, one velocity sample) step for step, run just before
  // each ODE step. A body enabled again by ODE's islands keeps its countdown, as in ODE.
  bool auto_disable = false;
  int idle_steps = 0;
  double idle_time_s = 0.0;
  std::vector<int> steps_left;
  std::vector<double> time_left_s;
  int ball_steps_left = 0;
  double ball_time_left_s = 0.0;

  struct ContactRecord {
    int foot;
    Eigen::Vector3d p_W;
    dJointFeedback* feedback;
  };
  std::vector<dJointFeedback> feedback_pool;
  std::vector<ContactRecord> contact_records;
  size_t feedback_used = 0;
  bool record_contacts = false;
  bool ball_touched_robot = false;  // in the last step's collisions (its last substep)

  SensedState sensed;  // what the sensors sense, filled from the bodies after each step

  // The server's self-collision rule (config.self_collision_rule.enabled; else null), its poses'
  // buffer and whether the game runs (World::SetSelfCollisionRuleActive).
  std::unique_ptr<SelfCollisionRule> rule;
  std::vector<Eigen::Isometry3d> rule_poses;
  bool rule_active = true;
  int rule_pairs = 0;

  const PhysicsConfig* physics = nullptr;
  const BallConfig* ball_config = nullptr;
  dSurfaceParameters surface{};
  dSurfaceParameters ball_ground_surface{}, ball_robot_surface{};

  // world_build.cc, in the constructor's order. FindTorsoAndFeet throws ModelError; the Create
  // stages throw OdeFailure.
  void FindTorsoAndFeet(const RobotModel& robot, const SensorConfig& sensors);
  void CreateWorldAndSpaces(const PhysicsConfig& p);
  // Link frames at the zero pose in the root frame: RobotModel::LinkPosesInRoot({}).
  void CreateBodiesAndGeoms(const RobotModel& robot, const std::vector<Eigen::Isometry3d>& T_root_L);
  void CreateJoints(const RobotModel& robot, const std::vector<Eigen::Isometry3d>& T_root_L, const PhysicsConfig& p);
  // The ball at rest at (0, 0, radius), with its contact surfaces (config.ball.enabled only).
  void CreateBall(const BallConfig& b);
  void AllocateStepBuffers(const RobotModel& robot, const PhysicsConfig& p);

  // world_step.cc.
  // Wakes the body and restarts its auto-disable countdown.
  void EnableBody(size_t link);
  void EnableBall();
  // Sets each hinge motor's velocity for this period: what the controller sent one cycle ago
  // (SimSpark timing) or the ideal servo's output. kBadCommand if one was not finite.
  StepStatus SendMotorCommands(const RobotModel& robot, const WorldConfig& config);
  // Contact joints of the robot with the ground (and itself, if enabled), then of the ball with
  // the ground and the robot; with `record`, the feet's contacts (with the ground or the ball)
  // get feedback for the sensors.
  void CollideAll(bool record);
  void CollideBall();
  // Drag on every body (the ball with its own coefficients) and the pending torso force.
  void ApplyDragAndTorsoForce();
  // SimSpark's auto-disable, then one ODE step of dt seconds with the configured stepper.
  void StepOde(double dt);
  void AutoDisable(double dt);
  // ODE's rule for one body and its countdown.
  void AutoDisableBody(dBodyID body, int& steps_left, double& time_left_s, double dt) const;
  static void NearCallback(void* data, dGeomID a, dGeomID b);
  void Collide(dGeomID a, dGeomID b);
  static void BallNearCallback(void* data, dGeomID a, dGeomID b);
  // The ball's contacts with `other` (the ground or a robot geom) with `surface`; a robot link
  // is the joint's body1 and, if it is a foot and `record_contacts`, gets feedback.
  void CollideBallWith(dGeomID other, const dSurfaceParameters& surface);
  // Feedback for a foot's contact joint `j` at `p_W` (body1 = the foot's link), if any is left.
  void RecordFootContact(int link, dJointID j, const dReal* p_W);
  bool TorsoFallen(const FallConfig& fall) const;

  // world_state.cc. CheckStateShape throws std::invalid_argument; WriteOdeState OdeFailure and
  // std::runtime_error.
  void SaveOdeState(WorldState& s) const;
  void CheckStateShape(const WorldState& s) const;
  void WriteOdeState(const WorldState& s);
};

}  // namespace naowalk::sim
