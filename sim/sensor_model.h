// SimSpark's perceptors as a function of plain values: what the robot's sensors report after a
// step, from the true state the world hands over (joint angles, torso motion, foot contact
// forces) and the sensors' own history. No ODE here: sim::World fills a SensedState from its
// bodies and calls Perceive(); a test can call it with made-up numbers.
//
// SimSpark timing (see world_config.h): perceived angles are rounded to SimSpark's 0.01 deg,
// joint rates are the change of the last two perceived angles over the step, and the
// accelerometer reports the value taken before the step, one cycle older than the rest.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sim/world_config.h"

namespace naowalk::sim {

// SimSpark's angles are degrees: a value in rad times this is the server's value; an agent
// reading the server divides by it, so that a value the world rounds to SimSpark's 2 decimals
// and the same value read from a message are equal bit for bit. The one constant of both ends
// (sim/sensor_model.cc, tools/agent/perception.cc, the tests' replay server).
inline constexpr double kRadToDeg = 180.0 / M_PI;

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
  std::vector<double> joint_angle_rad;  // per actuated joint, model order
  // Timing::kSimSpark: (this angle - the previous perceived angle) / step, as an agent computes
  // it (SimSpark sends no rates). Timing::kIdeal: the true rate.
  std::vector<double> joint_rate_radps;
  Eigen::Vector3d gyro_T = Eigen::Vector3d::Zero();  // torso angular velocity, torso frame
  // Specific force incl. gravity, torso frame; one cycle older than the rest in kSimSpark.
  Eigen::Vector3d accel_T = Eigen::Vector3d::Zero();
  std::array<FootSensor, 2> feet;  // [left, right]
};

// The sensors' Gaussian noise: splitmix64 seeding, then a 64-bit xorshift* stream with
// Box-Muller normals, so the same seed gives the same numbers on every platform.
class NoiseSource {
 public:
  explicit NoiseSource(uint64_t seed);
  // One draw of N(0, sigma^2); sigma <= 0 draws nothing and returns 0.
  double Normal(double sigma);
  // The generator's whole state, to save and restore it (FromState(s.state()) == s).
  uint64_t state() const { return state_; }
  static NoiseSource FromState(uint64_t state);
  bool operator==(const NoiseSource& other) const { return state_ == other.state_; }

 private:
  NoiseSource() = default;
  uint64_t Next();
  uint64_t state_ = 1;
};

// The parts of a WorldConfig the sensors use.
struct SensorModelSettings {
  Timing timing = Timing::kSimSpark;
  bool quantize_like_simspark = true;  // SensorConfig::quantize_like_simspark
  SensorNoise noise;
  double step_s = 0.02;
  double gravity_mps2 = -9.81;  // along world z
};
SensorModelSettings SensorModelSettingsOf(const WorldConfig& config);

// One robot-ground contact point of a foot and the force the ground puts on it.
struct FootContactForce {
  int foot = 0;                                   // 0 left, 1 right
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // contact point, world frame, m
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();  // force on the foot, world frame, N
};

// The true state the sensors sense, after a step (or a beam).
struct SensedState {
  double time_s = 0.0;
  std::vector<double> joint_angle_rad;                 // per actuated joint, model order
  std::vector<double> joint_rate_radps;                // true rates; read in Timing::kIdeal only
  Eigen::Matrix3d R_WT = Eigen::Matrix3d::Identity();  // torso orientation
  Eigen::Vector3d w_WT = Eigen::Vector3d::Zero();      // torso angular velocity, world frame
  Eigen::Vector3d v_WT = Eigen::Vector3d::Zero();      // torso COM velocity, world frame
  std::array<bool, 2> has_foot{false, false};          // the model has this foot link
  std::array<Eigen::Matrix3d, 2> R_WF{Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity()};
  std::array<Eigen::Vector3d, 2> p_WF{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  // link origins
  // The foot bodies' centres in their link frames: SimSpark's FRP gives the centre of pressure
  // about them, on its 2-decimal grid.
  std::array<Eigen::Vector3d, 2> p_FC{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::vector<FootContactForce> contacts;  // every robot-ground contact of a foot, any order
};

// Everything the sensors carry from one perception to the next.
struct SensorState {
  SensorReadings readings;  // the latest perception; a foot whose contacts carry no force keeps it
  std::vector<double> previous_perceived_angle_rad;               // SimSpark timing: for the joint rates
  Eigen::Vector3d previous_v_WT = Eigen::Vector3d::Zero();        // for the acceleration
  Eigen::Vector3d accel_before_step_T = Eigen::Vector3d::Zero();  // SimSpark's stale ACC
  NoiseSource noise{0};
};

// A fresh state for `joint_count` actuated joints and the noise seed.
SensorState InitialSensorState(size_t joint_count, uint64_t noise_seed);

// One perception of `sensed` after a step: replaces state.readings and advances the history
// and the noise. Draws, in order: per joint the angle noise (and the rate noise in
// Timing::kIdeal), per axis the gyro then the accelerometer noise, per foot in contact the
// three force components. `sensed`'s vectors must be sized as the state's; no allocation.
void Perceive(const SensorModelSettings& settings, const SensedState& sensed, SensorState& state);

// The perception right after a beam: the torso at rest, the stale accelerometer at +g up, one
// Perceive() (which remembers these angles for the next rates), then time 0 and, in
// Timing::kSimSpark, zero joint rates.
void PerceiveAfterBeam(const SensorModelSettings& settings, const SensedState& sensed, SensorState& state);

}  // namespace naowalk::sim
