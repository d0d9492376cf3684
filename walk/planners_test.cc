#include "walk/planners.h"

#include <gtest/gtest.h>

#include <cmath>

namespace naowalk::walk {
namespace {

// Central differences with h = 1e-4 s on trajectories of curvature ~omega^2 x ~ 1 m/s^2:
// truncation ~h^2 x'''' ~ 1e-7, rounding ~1e-16 / h^2 ~ 1e-8.
constexpr double kFdStepS = 1e-4;
constexpr double kFdTolerance = 1e-6;
constexpr double kExact = 1e-12;

TEST(WalkComPlanner, SatisfiesLipmAndBoundaryConditions) {
  // eq:com_traj_x0xf with x_f the midpoint of the current and next support foot.
  const double f_i = 0.05, f_next = 0.09;
  const ComPlan1d plan{f_i, 0.03, 0.5 * (f_i + f_next), 0.1, 0.35, 5.7};
  EXPECT_NEAR(plan.Eval(plan.t0).x, plan.x0, kExact);
  EXPECT_NEAR(plan.Eval(plan.tf).x, plan.xf, kExact);
  for (double t = plan.t0 + 0.01; t < plan.tf - 0.005; t += 0.01) {
    const double xm = plan.Eval(t - kFdStepS).x, x = plan.Eval(t).x, xp = plan.Eval(t + kFdStepS).x;
    const double xddot = (xp - 2 * x + xm) / (kFdStepS * kFdStepS);
    EXPECT_NEAR(xddot, plan.omega * plan.omega * (x - plan.r), kFdTolerance * 100) << t;
    EXPECT_NEAR((xp - xm) / (2 * kFdStepS), plan.Eval(t).v, kFdTolerance) << t;
    EXPECT_NEAR(plan.Eval(t).a, plan.omega * plan.omega * (x - plan.r), kExact);
  }
}

TEST(WalkComPlanner, LateralSwayBulgesTowardSupportFoot) {
  // Steady lateral walking: x_0 = x_f = 0, ZMP at the support foot y = +0.055.
  const ComPlan1d plan{0.055, 0.0, 0.0, 0.0, 0.25, 5.5};
  const double mid = plan.Eval(0.125).x;
  EXPECT_NEAR(mid, 0.055 * (1.0 - 1.0 / std::cosh(5.5 * 0.125)), kExact);
  EXPECT_GT(mid, 0.0);
  // Velocity at the end equals minus the start velocity, so the next step (ZMP mirrored)
  // continues without a velocity jump.
  EXPECT_NEAR(plan.Eval(0.0).v, -plan.Eval(0.25).v, kExact);
}

TEST(WalkComPlanner, RampContinuationSatisfiesLipm) {
  const double omega = 5.5, r0 = 0.05, rdot = -0.5;
  for (double tau = 0.01; tau < 0.1; tau += 0.01) {
    const auto x = [&](double t) { return LipmRampContinuation(0.02, 0.1, r0, rdot, omega, t).x; };
    const double xddot = (x(tau + kFdStepS) - 2 * x(tau) + x(tau - kFdStepS)) / (kFdStepS * kFdStepS);
    EXPECT_NEAR(xddot, omega * omega * (x(tau) - (r0 + rdot * tau)), kFdTolerance * 100);
  }
  const Sample1d s0 = LipmRampContinuation(0.02, 0.1, r0, rdot, omega, 0.0);
  EXPECT_NEAR(s0.x, 0.02, kExact);
  EXPECT_NEAR(s0.v, 0.1, kExact);
}

TEST(WalkZmpPlanner, PiecewiseWithoutDoubleSupport) {
  const Eigen::Vector2d f_i(0.0, 0.055), f_next(0.04, -0.055);
  EXPECT_EQ(ZmpReference(f_i, f_next, 0.0, 0.25, 0.0), f_i);
  EXPECT_EQ(ZmpReference(f_i, f_next, 0.2499, 0.25, 0.0), f_i);
  EXPECT_EQ(ZmpReference(f_i, f_next, 0.25, 0.25, 0.0), f_next);  // jumps at T_ss
}

TEST(WalkZmpPlanner, LinearDuringDoubleSupport) {
  const Eigen::Vector2d f_i(0.0, 0.055), f_next(0.04, -0.055);
  const double t_ss = 0.25, t_ds = 0.1;
  EXPECT_EQ(ZmpReference(f_i, f_next, 0.1, t_ss, t_ds), f_i);
  for (double t = t_ss; t < t_ss + t_ds; t += 0.01) {
    const Eigen::Vector2d expected = f_i + (f_next - f_i) * (t - t_ss) / t_ds;  // eq:zmpEquation
    EXPECT_LT((ZmpReference(f_i, f_next, t, t_ss, t_ds) - expected).norm(), kExact) << t;
  }
  EXPECT_EQ(ZmpReference(f_i, f_next, t_ss + t_ds, t_ss, t_ds), f_next);
}

TEST(WalkSwingPlanner, PassesControlPointsWithZeroVerticalVelocityAtEnds) {
  SwingTrajectory s;
  s.start_W = geometry::Pose2d{-0.04, 0.055, 0.1};
  s.target_W = geometry::Pose2d{0.08, 0.06, 0.3};
  s.z_swing_m = 0.025;
  s.duration_s = 0.3;
  const Eigen::Vector4d p0 = s.Eval(0.0), pm = s.Eval(0.15), p1 = s.Eval(0.3);
  EXPECT_LT((p0 - Eigen::Vector4d(-0.04, 0.055, 0.0, 0.1)).norm(), kExact);
  EXPECT_LT((pm - Eigen::Vector4d(0.02, 0.0575, 0.025, 0.2)).norm(), kExact);
  EXPECT_LT((p1 - Eigen::Vector4d(0.08, 0.06, 0.0, 0.3)).norm(), kExact);
  // Zero vertical velocity at lift-off and touch-down, analytically and by finite differences.
  EXPECT_NEAR(s.Velocity(0.0)[2], 0.0, kExact);
  EXPECT_NEAR(s.Velocity(0.3)[2], 0.0, kExact);
  EXPECT_NEAR((s.Eval(kFdStepS)[2] - s.Eval(0.0)[2]) / kFdStepS, 0.0, 1e-3);
  EXPECT_NEAR((s.Eval(0.3)[2] - s.Eval(0.3 - kFdStepS)[2]) / kFdStepS, 0.0, 1e-3);
  // The apex is the highest point, and the foot never dips below the ground.
  for (double t = 0.0; t <= 0.3; t += 0.005) {
    EXPECT_LE(s.Eval(t)[2], 0.025 + kExact);
    EXPECT_GE(s.Eval(t)[2], -kExact);
  }
  // The velocity matches finite differences everywhere (C1 across the middle knot).
  for (double t = 0.01; t < 0.3; t += 0.01) {
    const Eigen::Vector4d fd = (s.Eval(t + kFdStepS) - s.Eval(t - kFdStepS)) / (2 * kFdStepS);
    EXPECT_LT((fd - s.Velocity(t)).norm(), kFdTolerance * 10) << t;
  }
}

TEST(WalkSinusoidPlanner, HeightPeaksMidSingleSupport) {
  const double t_ss = 0.3, t_step = 0.3;
  const SinusoidSample mid = GlobalSinusoid(0.15, t_step, t_ss, 0.35, 0.01, 0.05, 0.02);
  EXPECT_NEAR(mid.z_c_m, 0.36, kExact);
  const SinusoidSample start = GlobalSinusoid(0.0, t_step, t_ss, 0.35, 0.01, 0.05, 0.02);
  EXPECT_NEAR(start.z_c_m, 0.34, kExact);
  EXPECT_NEAR(start.pitch_rad, 0.05, kExact);
  EXPECT_NEAR(start.arm_phase, -1.0, kExact);
  EXPECT_NEAR(GlobalSinusoid(t_step, t_step, t_ss, 0.35, 0.01, 0.05, 0.02).arm_phase, 1.0, kExact);
  // zddot is the second derivative of z.
  const auto z = [&](double t) { return GlobalSinusoid(t, t_step, t_ss, 0.35, 0.01, 0.05, 0.02).z_c_m; };
  const double fd = (z(0.1 + kFdStepS) - 2 * z(0.1) + z(0.1 - kFdStepS)) / (kFdStepS * kFdStepS);
  EXPECT_NEAR(fd, GlobalSinusoid(0.1, t_step, t_ss, 0.35, 0.01, 0.05, 0.02).zddot_c_mps2, 1e-4);
}

}  // namespace
}  // namespace naowalk::walk
