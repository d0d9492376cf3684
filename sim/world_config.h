// Physics, servo, sensor and fall settings of a simulated world. The defaults are SimSpark's
// (rcssserver3d 0.7.3, see ../shared/reference/nao_simspark.md §1.7, §1.8, §2); configs/world.yaml
// states the same values. Anything else is an explicit, documented option.
#pragma once

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/config_error.h"

namespace naowalk::sim {

enum class Stepper {
  kWorldStep,  // dWorldStep, the big-matrix Dantzig solver SimSpark uses (default)
  kQuickStep,  // dWorldQuickStep with an iteration count: an option, known to diverge at 0.02 s
};

// The control period (s): SimSpark's server cycle, the walk engine's tick (walk::kTickS) and
// the simulated time one World::Step() advances. physics.step_s must equal it.
inline constexpr double kControlPeriodS = 0.02;

struct PhysicsConfig {
  // The control period, exactly kControlPeriodS (ValidateWorldConfig): each World::Step()
  // advances step_s; one dWorldStep per period in SimSpark.
  double step_s = kControlPeriodS;
  // Option: split each period into this many ODE steps of step_s / substeps. More is finer,
  // slower physics at the same control rate; safe range 1..10.
  int substeps = 1;
  Stepper stepper = Stepper::kWorldStep;
  int quickstep_iterations = 20;  // QuickStep only
  double gravity_mps2 = -9.81;
  double world_cfm = 1e-5;
  double world_erp = 0.2;    // ODE default; SimSpark does not set it
  bool auto_disable = true;  // SimSpark enables ODE auto-disable (default thresholds)
  double contact_surface_layer_m = 0.001;
  int max_contacts_per_pair = 4;
  double contact_mu = std::numeric_limits<double>::infinity();
  double contact_soft_erp = 0.4;  // foot/body-ground mix of 0.6 (robot) and 0.2 (ground)
  double contact_soft_cfm = 1e-4;
  double contact_slip = 5e-3;   // force-dependent slip, both directions
  double linear_drag = 0.01;    // force = -k v on every body
  double angular_drag = 0.01;   // torque = -k w on every body
  bool self_collision = false;  // SimSpark disables collisions inside a robot
  double joint_stop_erp = 0.8;
  double joint_stop_cfm = 1e-8;
  double joint_cfm = 1e-8;
  double joint_fudge_factor = 1e-5;
  double joint_bounce = 1.0;
};

// When the controller's commands act, and how fresh its perceptions are.
//
// kSimSpark (default) is rcssserver3d's agent loop: the controller sends one velocity per
// joint (rad/s, as a hinge effector receives it), and a command sent in reply to perception n
// first acts in the step that perception n + 2 reports, one cycle after it was sent. The
// accelerometer is computed before the physics step, so it is one cycle older than the other
// perceptors. SimSpark sends no joint rates: the world reports the change of the last two
// perceived angles over the step, which any agent can compute. Any servo law lives on the
// controller's side (loop::ServoStage, tools/loop/servo_stage.h).
//
// kIdeal is not SimSpark: an in-world position servo (ServoConfig) acts on the true joint
// angle in the same step, the accelerometer is fresh and joint rates are the true ones. No
// SimSpark agent can do this; figures measured with it do not transfer to the server.
enum class Timing { kSimSpark, kIdeal };
const char* ToString(Timing timing);

struct ServoConfig {
  // The in-world servo of Timing::kIdeal: velocity command = target_velocity +
  // kp (target - angle) + kd (target_velocity - rate). kp = 1/step_s would close the error in
  // one period; lower is softer. Safe range 1..60.
  double kp_per_s = 40.0;
  double kd = 0.0;  // dimensionless rate-error gain, safe range 0..1
  // SimSpark writes a new motor velocity only while the joint is strictly inside its limits
  // (both timings).
  bool gate_at_limits = true;
};

// Standard deviations of optional Gaussian noise, SI units. SimSpark adds none.
struct SensorNoise {
  double joint_angle_rad = 0.0;
  double joint_rate_radps = 0.0;
  double gyro_radps = 0.0;
  double accel_mps2 = 0.0;
  double foot_force_n = 0.0;
};

struct SensorConfig {
  // SimSpark prints perceptor values with 2 decimals (degrees, deg/s, m/s^2, N, m).
  bool quantize_like_simspark = true;
  SensorNoise noise;
  // Links whose contacts make up each foot's force and centre of pressure: [left, right].
  // Each foot is its link and every link below it (type 4's toes ltoe/rtoe). A World throws
  // ModelError when its model lacks one of these links or the torso link.
  std::vector<std::string> foot_links{"lfoot", "rfoot"};
  std::string torso_link = "torso";
};

struct FallConfig {
  double min_torso_height_m = 0.25;  // SimSpark's "not standing" height
  double min_torso_up_z = 0.6;       // torso z axis, world z component
};

// One kind of contact of the ball (SimSpark's mixing of the ball's and the other collider's
// surface, ../shared/reference/nao_simspark.md §2.3, "Effective contact parameters").
struct BallContactConfig {
  double mu = std::numeric_limits<double>::infinity();
  double soft_erp = 0.35;
  double soft_cfm = 0.05;
  double slip = 0.3025;  // force-dependent slip, both directions
  // Restitution of the normal speed, applied above bounce_min_speed_mps: 0 none, 1 elastic.
  double bounce = 0.8;
  double bounce_min_speed_mps = 0.8;
};

// SimSpark's ball (ball.rsg, naosoccersim.rb; nao_simspark.md §2.3-2.5): a solid sphere that
// starts at rest at (0, 0, radius_m), with drag and its own contacts with the ground and with any
// geom of the robot. Off by default, unlike SimSpark, which always has one: every golden run,
// tuned walk and figure of naowalk was made without one, and a world with a ball is another
// world. Its trajectory hash covers the ball; dWorldStep solves the ball's island apart, so a
// ball touching only the ground leaves the robot bit for bit (sim/ball_test.cc), but QuickStep
// (an option) shuffles its rows with ODE's global dRand, which the ball's island draws from too.
// naowalk serve always has it on.
struct BallConfig {
  bool enabled = false;
  double radius_m = 0.042;
  double mass_kg = 0.026;
  double linear_drag = 0.01;      // force = -k v
  double angular_drag = 0.00005;  // torque = -k w
  BallContactConfig ground;       // ball-ground, the defaults above
  // Ball-robot (any geom of the robot): mu, soft ERP, soft CFM, slip, bounce, bounce_min_speed_mps.
  BallContactConfig robot{std::numeric_limits<double>::infinity(), 0.55, 0.02505, 0.3025, 0.8, 0.8};
};

// rcssserver3d's self-collision rule (SoccerRuleAspect::AnalyseSelfCollisionFouls, naosoccersim.rb's
// FoulOnSelfCollisions true): after every step, two of the robot's box colliders (torso, upper and
// lower arms, thighs, shanks, feet, toes; not a thigh with the torso, nor a shank, foot or toe with
// the link above it) that overlap by more than tolerance_m along every separating axis freeze the
// joints of both limbs (a leg's hip to ankle and toe, an arm's shoulder to elbow) for frozen_s: their
// hinge motors get 0 rad/s whatever is sent. A frozen joint cannot be frozen again until frozen_s +
// thaw_s after. The server applies it while the game runs (PlayOn, kick-offs); naowalk's world,
// which has no play modes, always unless World::SetSelfCollisionRuleActive(false).
struct SelfCollisionRuleConfig {
  bool enabled = true;
  double tolerance_m = 0.04;  // SelfCollisionsTolerance
  double frozen_s = 1.0;      // SelfCollisionJointFrozenTime
  double thaw_s = 2.0;        // SelfCollisionJointThawTime
};

struct WorldConfig {
  Timing timing = Timing::kSimSpark;
  PhysicsConfig physics;
  ServoConfig servo;
  SensorConfig sensors;
  FallConfig fall;
  BallConfig ball;
  SelfCollisionRuleConfig self_collision_rule;
};

// Reads a world configuration. Missing keys keep the defaults above; unknown keys, wrong types
// and out-of-range values throw ConfigError naming the file and the key.
WorldConfig LoadWorldConfig(const std::string& yaml_path);
WorldConfig ParseWorldConfig(const std::string& yaml_text, const std::string& source_name);
// The configuration as YAML, every key written (for the effective configuration of a run).
std::string WorldConfigToYaml(const WorldConfig& config);
// The checks every configuration passes (also one built in code, when a World is made). Throws
// ConfigError naming `source_name` and the key when sensors.foot_links is not two link names,
// a link name is empty or has characters other than letters, digits and _ - . /, physics.step_s
// is not the control period kControlPeriodS, physics.substeps is below 1, or ball.radius_m or
// ball.mass_kg is not above 0.
void ValidateWorldConfig(const WorldConfig& config, const std::string& source_name);

}  // namespace naowalk::sim
