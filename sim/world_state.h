// The whole state of a sim::World, bit for bit: what World::SaveState() returns and
// World::RestoreState() takes. A plain, copyable value; no ODE types. Restoring it into the same
// world, or into another world built from the same model and configuration, continues the
// trajectory exactly as the saved world would have (same poses, sensor readings and noise).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/sensor_model.h"

namespace naowalk::sim {

// What a state belongs to: the world's model and configuration. Shared by every state a world
// saves, so saving copies a pointer, not the description.
struct WorldStateOrigin {
  std::string model_name;
  std::string model_source;  // the model's file, for messages
  size_t link_count = 0, joint_count = 0, actuated_count = 0;
  uint64_t model_hash = 0;  // over every link, shape, joint and limit of the model
  std::string config_yaml;  // WorldConfigToYaml of the world's configuration
};

// One rigid body (a link), as ODE holds it; world frame, SI units.
struct BodyState {
  std::array<double, 3> p_W{};                  // COM position
  std::array<double, 4> q_WB{};                 // orientation quaternion (w, x, y, z), as ODE keeps it
  std::array<double, 12> R_WB{};                // ODE's 3x4 rotation matrix (not always exactly q's)
  std::array<double, 3> v_W{}, w_W{};           // linear and angular velocity
  std::array<double, 3> force_W{}, torque_W{};  // ODE's accumulators (kept by disabled bodies)
  bool enabled = true;
  int auto_disable_steps_left = 0;  // SimSpark's auto-disable countdown (world_step.cc)
  double auto_disable_time_left_s = 0.0;
};

struct WorldState {
  std::shared_ptr<const WorldStateOrigin> origin;
  std::vector<BodyState> bodies;             // per link, model order
  bool has_ball = false;                     // the configuration's ball.enabled
  BodyState ball;                            // the ball's body, if has_ball
  std::vector<int> geom_order;               // the robot's collision geoms in the collision space's order
  std::vector<double> motor_velocity_radps;  // per model joint: the hinge motor's velocity (0 if fixed)
  // Agent timing: targets (ideal timing), the velocities received this cycle and those in flight.
  std::vector<double> target_angle_rad, target_velocity_radps, velocity_command_radps, velocity_in_flight_radps;
  Eigen::Vector3d torso_force_W = Eigen::Vector3d::Zero();  // pending ApplyTorsoForce
  SensorState sensors;                                      // readings, sensor history and the noise generator
  long step_count = 0;
  bool fallen = false, dead = false;
  uint64_t trajectory_hash = 0;
  unsigned long ode_random_seed = 0;  // ODE's global dRand seed (QuickStep reorders with it)
  // The self-collision rule's game: running or not, its step count and, per actuated joint, the
  // step it was last frozen at (empty without the rule).
  bool rule_active = true;
  long rule_step = 0;
  std::vector<long> rule_frozen_at;
};

}  // namespace naowalk::sim
