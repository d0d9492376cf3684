#pragma once
// Footstep planner (first level of the paper's planner hierarchy): footholds from the step
// command (x, y, theta) and the constraints (step length/width/turn limits, foot separation,
// per-step change limit). Poses are in the odometry frame W.

#include <Eigen/Core>

#include "walk/nao_joints.h"
#include "walk/pose2d.h"

namespace naowalk::walk {

// What the caller asks for. The step is the body displacement per step in the robot frame:
// x forward (m), y left (m), theta counter-clockwise (rad).
struct WalkCommand {
  bool walk = false;
  double step_x_m = 0, step_y_m = 0, step_theta_rad = 0;
};

// Step command that realises a body velocity vx (m/s), vy (m/s), omega (rad/s) with steps of
// period t_step_s = T_ss + T_ds (s): step = velocity * t_step. walk = true unless all are zero.
WalkCommand CommandFromVelocity(double vx_mps, double vy_mps, double omega_radps, double t_step_s);

struct FootstepLimits {
  double min_step_x_m = -0.05, max_step_x_m = 0.10;
  double max_step_y_m = 0.05;
  double max_step_theta_rad = 0.4;
  double foot_separation_m = 0.11;  // nominal sole distance
  double min_foot_separation_m = 0.09, max_foot_separation_m = 0.20;
  double ramp_x_m = 0.01, ramp_y_m = 0.01, ramp_theta_rad = 0.1;  // per-step change limits
};

// One planned foothold.
struct Footstep {
  Foot foot = Foot::kLeft;  // the foot placed here
  geometry::Pose2d pose_W;  // of its sole
};

// Pure planner; the engine keeps the state (applied step, feet poses). A step (x, y, theta) is
// the body displacement per step (m, m, rad), clamped and ramped per component, so it stays a
// vector; the feet are poses.
class FootstepPlanner {
 public:
  explicit FootstepPlanner(const FootstepLimits& limits);

  // Command step clamped to the limits (x, y, theta); zero if !command.walk.
  Eigen::Vector3d Target(const WalkCommand& command) const;
  // Moves the applied step toward target by at most the per-step ramp limits.
  Eigen::Vector3d Ramp(const Eigen::Vector3d& applied, const Eigen::Vector3d& target) const;
  // Foot that swings first for a step: the foot on the side of the lateral motion, else of the
  // turn, else the left foot (right foot supports).
  Foot FirstSwingFoot(const Eigen::Vector3d& step) const;
  // Foothold of the swing foot given the support foot's pose and the applied step. The robot
  // frame B sits half a separation beside the support foot; the swing foot lands at
  // B (+) (x, dy, dtheta) (+) (0, +-separation/2), with dy = 2 y and dtheta = 2 theta when the
  // swing foot is on the side of that motion (it leads) and 0 when it follows, so the body moves
  // (x, y, theta) per step on average. Lateral distance is clamped to the separation limits
  // (feet never cross). A zero step is the closing step: feet side by side, same yaw.
  Footstep Plan(Foot support, const geometry::Pose2d& support_W, const Eigen::Vector3d& step) const;

  const FootstepLimits& limits() const { return limits_; }

 private:
  FootstepLimits limits_;
};

}  // namespace naowalk::walk
