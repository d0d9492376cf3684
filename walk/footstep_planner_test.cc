#include "walk/footstep_planner.h"

#include <gtest/gtest.h>

#include <cmath>

namespace naowalk::walk {
namespace {

constexpr double kExact = 1e-12;

// Walks the planner alone for n steps, starting side by side, and returns the feet.
struct PlannerWalk {
  geometry::Pose2d feet[2];
  int lead_first_swing = -1;
  bool crossed = false;
  double min_sep = 1e9;
};

PlannerWalk Walk(const FootstepPlanner& planner, const WalkCommand& cmd, int steps, int stop_steps) {
  PlannerWalk w;
  const double half = 0.5 * planner.limits().foot_separation_m;
  w.feet[0] = geometry::Pose2d{0, half, 0};
  w.feet[1] = geometry::Pose2d{0, -half, 0};
  Eigen::Vector3d applied = Eigen::Vector3d::Zero();
  Foot swing = planner.FirstSwingFoot(planner.Target(cmd));
  w.lead_first_swing = swing == Foot::kLeft ? 0 : 1;
  for (int k = 0; k < steps + stop_steps; ++k) {
    WalkCommand c = cmd;
    if (k >= steps) c.walk = false;
    applied = planner.Ramp(applied, planner.Target(c));
    const Foot support = Other(swing);
    const Footstep fs = planner.Plan(support, w.feet[support == Foot::kLeft ? 0 : 1], applied);
    EXPECT_EQ(fs.foot, swing);
    w.feet[swing == Foot::kLeft ? 0 : 1] = fs.pose_W;
    // Left foot must stay on the left of the right foot, in the right foot's frame.
    const geometry::Pose2d rel = Relative(w.feet[1], w.feet[0]);
    w.crossed = w.crossed || rel.y_m < planner.limits().min_foot_separation_m - 1e-9;
    w.min_sep = std::min(w.min_sep, rel.y_m);
    swing = Other(swing);
  }
  return w;
}

TEST(WalkFootstepPlanner, GoesTheCommandedWayForEachSign) {
  const FootstepPlanner planner{FootstepLimits{}};
  for (double sx : {-1.0, 1.0}) {
    const WalkCommand cmd{true, sx * 0.03, 0.0, 0.0};
    const PlannerWalk w = Walk(planner, cmd, 20, 0);
    EXPECT_GT(sx * w.feet[0].x_m, 0.3);
    EXPECT_GT(sx * w.feet[1].x_m, 0.3);
    EXPECT_FALSE(w.crossed);
  }
  for (double sy : {-1.0, 1.0}) {
    const WalkCommand cmd{true, 0.0, sy * 0.02, 0.0};
    const PlannerWalk w = Walk(planner, cmd, 20, 0);
    EXPECT_GT(sy * 0.5 * (w.feet[0].y_m + w.feet[1].y_m), 0.2);
    EXPECT_EQ(w.lead_first_swing, sy > 0 ? 0 : 1);  // led by the foot on the side of motion
    EXPECT_FALSE(w.crossed);
  }
  for (double st : {-1.0, 1.0}) {
    const WalkCommand cmd{true, 0.0, 0.0, st * 0.2};
    const PlannerWalk w = Walk(planner, cmd, 6, 0);
    EXPECT_GT(st * w.feet[0].yaw_rad, 0.6);
    EXPECT_GT(st * w.feet[1].yaw_rad, 0.6);
    EXPECT_EQ(w.lead_first_swing, st > 0 ? 0 : 1);
    EXPECT_FALSE(w.crossed);
  }
}

TEST(WalkFootstepPlanner, LimitsRampAndSeparation) {
  FootstepLimits limits;
  const FootstepPlanner planner{limits};
  const Eigen::Vector3d t = planner.Target(WalkCommand{true, 1.0, -1.0, 5.0});
  EXPECT_EQ(t, Eigen::Vector3d(limits.max_step_x_m, -limits.max_step_y_m, limits.max_step_theta_rad));
  EXPECT_EQ(planner.Target(WalkCommand{false, 0.05, 0, 0}), Eigen::Vector3d::Zero());
  EXPECT_EQ(planner.Target(WalkCommand{true, NAN, 0, 0}), Eigen::Vector3d::Zero());
  const Eigen::Vector3d r = planner.Ramp(Eigen::Vector3d::Zero(), t);
  EXPECT_NEAR(r.x(), limits.ramp_x_m, kExact);
  EXPECT_NEAR(r.y(), -limits.ramp_y_m, kExact);
  EXPECT_NEAR(r.z(), limits.ramp_theta_rad, kExact);
  // A large sideways lead step is capped at the maximum separation.
  const Footstep fs = planner.Plan(Foot::kRight, geometry::Pose2d{0, -0.055, 0}, Eigen::Vector3d(0, 0.08, 0));
  EXPECT_NEAR(fs.pose_W.y_m + 0.055, limits.max_foot_separation_m, kExact);
  // Diagonal walking while turning never crosses the feet.
  const PlannerWalk w = Walk(planner, WalkCommand{true, 0.05, -0.03, -0.3}, 40, 0);
  EXPECT_FALSE(w.crossed) << w.min_sep;
}

TEST(WalkFootstepPlanner, StopEndsWithFeetSideBySide) {
  const FootstepPlanner planner{FootstepLimits{}};
  const PlannerWalk w = Walk(planner, WalkCommand{true, 0.06, 0.02, 0.15}, 15, 12);
  const geometry::Pose2d rel = Relative(w.feet[1], w.feet[0]);
  EXPECT_NEAR(rel.x_m, 0.0, kExact);
  EXPECT_NEAR(rel.y_m, FootstepLimits{}.foot_separation_m, kExact);
  EXPECT_NEAR(rel.yaw_rad, 0.0, kExact);
}

TEST(WalkFootstepPlanner, VelocityToStep) {
  const WalkCommand c = CommandFromVelocity(0.2, -0.1, 0.5, 0.25);
  EXPECT_TRUE(c.walk);
  EXPECT_NEAR(c.step_x_m, 0.05, kExact);
  EXPECT_NEAR(c.step_y_m, -0.025, kExact);
  EXPECT_NEAR(c.step_theta_rad, 0.125, kExact);
  EXPECT_FALSE(CommandFromVelocity(0, 0, 0, 0.25).walk);
}

}  // namespace
}  // namespace naowalk::walk
