#include "walk/footstep_planner.h"

#include <algorithm>
#include <cmath>

namespace naowalk::walk {

using geometry::Pose2d;

WalkCommand CommandFromVelocity(double vx_mps, double vy_mps, double omega_radps, double t_step_s) {
  WalkCommand c;
  c.step_x_m = vx_mps * t_step_s;
  c.step_y_m = vy_mps * t_step_s;
  c.step_theta_rad = omega_radps * t_step_s;
  c.walk = vx_mps != 0.0 || vy_mps != 0.0 || omega_radps != 0.0;
  return c;
}

FootstepPlanner::FootstepPlanner(const FootstepLimits& limits) : limits_(limits) {}

Eigen::Vector3d FootstepPlanner::Target(const WalkCommand& command) const {
  if (!command.walk) return Eigen::Vector3d::Zero();
  const auto finite_or_zero = [](double v) { return std::isfinite(v) ? v : 0.0; };
  return {std::clamp(finite_or_zero(command.step_x_m), limits_.min_step_x_m, limits_.max_step_x_m),
          std::clamp(finite_or_zero(command.step_y_m), -limits_.max_step_y_m, limits_.max_step_y_m),
          std::clamp(finite_or_zero(command.step_theta_rad), -limits_.max_step_theta_rad, limits_.max_step_theta_rad)};
}

Eigen::Vector3d FootstepPlanner::Ramp(const Eigen::Vector3d& applied, const Eigen::Vector3d& target) const {
  const Eigen::Vector3d limit(limits_.ramp_x_m, limits_.ramp_y_m, limits_.ramp_theta_rad);
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    out[i] = applied[i] + std::clamp(target[i] - applied[i], -limit[i], limit[i]);
  }
  return out;
}

Foot FootstepPlanner::FirstSwingFoot(const Eigen::Vector3d& step) const {
  if (step.y() != 0.0) return step.y() > 0.0 ? Foot::kLeft : Foot::kRight;
  if (step.z() != 0.0) return step.z() > 0.0 ? Foot::kLeft : Foot::kRight;
  return Foot::kLeft;
}

Footstep FootstepPlanner::Plan(Foot support, const Pose2d& support_W, const Eigen::Vector3d& step) const {
  const Foot swing = Other(support);
  const double side = swing == Foot::kLeft ? 1.0 : -1.0;  // +1: the swing foot is on the left
  const double half = 0.5 * limits_.foot_separation_m;
  // Robot frame B beside the support foot, then B' = B (+) (x, dy, dtheta).
  const Pose2d B = Compose(support_W, Pose2d{0.0, side * half, 0.0});
  const bool lead_y = step.y() * side > 0.0;
  const bool lead_theta = step.z() * side > 0.0;
  const double dy = lead_y ? 2.0 * step.y() : 0.0;
  const double dtheta = lead_theta ? 2.0 * step.z() : 0.0;
  const Pose2d B_next = Compose(B, Pose2d{step.x(), dy, dtheta});
  Pose2d target = Compose(B_next, Pose2d{0.0, side * half, 0.0});
  // Keep the lateral distance, measured in the support foot's frame, inside the limits.
  Pose2d rel = Relative(support_W, target);
  rel.y_m = side * std::clamp(side * rel.y_m, limits_.min_foot_separation_m, limits_.max_foot_separation_m);
  target = Compose(support_W, rel);
  return Footstep{swing, target};
}

}  // namespace naowalk::walk
