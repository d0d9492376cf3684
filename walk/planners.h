#pragma once
// Reference trajectory planners of the paper (section "Reference Trajectories Planner"):
// ZMP planner (eq:zmpEquation), swing-leg cubic spline, global sinusoidal planner and the
// analytic LIPM COM planner (eq:com_traj_x0xf). Pure functions of time; units m, s, rad.
// Time t is the time since the start of the current step (0 <= t <= T_ss + T_ds).

#include <Eigen/Core>

#include "walk/pose2d.h"

namespace naowalk::walk {

// eq:zmpEquation: r = f_i for 0 <= t < T_ss, then f_i + L_s (t - T_ss) / T_ds for
// T_ss <= t < T_ss + T_ds with L_s = f_next - f_i; r = f_next from T_ss + T_ds on. With
// T_ds = 0 the ZMP jumps to f_next at t = T_ss. Positions in any horizontal frame (m).
Eigen::Vector2d ZmpReference(const Eigen::Vector2d& f_i, const Eigen::Vector2d& f_next, double t_s, double t_ss_s,
                             double t_ds_s);

// Position, velocity and acceleration of a 1-D trajectory sample.
struct Sample1d {
  double x = 0.0;
  double v = 0.0;
  double a = 0.0;
};

// eq:com_traj_x0xf, the LIPM solution xddot = omega^2 (x - r) through (t0, x0) and (tf, xf):
//   x(t) = r + [(r - xf) sinh(omega (t - t0)) + (x0 - r) sinh(omega (t - tf))]
//              / sinh(omega (t0 - tf)).
// The paper takes xf = (f_i + f_{i+1}) / 2. Requires tf > t0 and omega > 0.
struct ComPlan1d {
  double r = 0.0;  // ZMP during the segment (m)
  double x0 = 0.0, xf = 0.0;
  double t0 = 0.0, tf = 1.0;
  double omega = 1.0;  // 1/s
  Sample1d Eval(double t_s) const;
};

// Continuation of the LIPM from (x0, v0) at t0 while the ZMP moves linearly, r(t) = r0 +
// rdot (t - t0) (the double-support segment of eq:zmpEquation); exact for the LIPM:
//   x = r + (x0 - r0) cosh(omega tau) + (v0 - rdot) / omega sinh(omega tau).
Sample1d LipmRampContinuation(double x0, double v0, double r0, double rdot, double omega, double tau_s);

// Clamped cubic spline through three knots (t = 0, T/2, T) with zero slope at both ends: the
// swing planner's curve for one coordinate.
struct SwingSpline1d {
  double y0 = 0.0, y_mid = 0.0, y1 = 0.0;
  double duration_s = 1.0;
  Sample1d Eval(double t_s) const;  // t clamped to [0, duration]
};

// Swing-foot trajectory: x, y, yaw go from start to target through their midpoint; z goes
// 0 -> z_swing -> 0 with zero vertical velocity at lift-off and touch-down. Sole poses in the
// odometry frame W; z is the sole height above the ground.
struct SwingTrajectory {
  geometry::Pose2d start_W;
  geometry::Pose2d target_W;
  double z_swing_m = 0.02;
  double duration_s = 0.25;
  // (x, y, z, yaw) of the sole at time t since lift-off.
  Eigen::Vector4d Eval(double t_s) const;
  Eigen::Vector4d Velocity(double t_s) const;
};

// Global sinusoidal planner: lower-body height, torso pitch and arm swing for a step of
// duration T_step = T_ss + T_ds, at time t within the step.
//   z_c(t)     = z_0 + A_z cos(2 pi t / T_step + phi)      (eq:verticalCOM), phi = -pi T_ss/T_step
//                so the COM is highest mid single support;
//   theta(t)   = TI_to + A_to sin(2 pi t / T_step);
//   arm(t)     = -cos(pi t / T_step) in [-1, 1]: -1 at the start of the step, +1 at its end.
struct SinusoidSample {
  double z_c_m = 0.0, zdot_c_mps = 0.0, zddot_c_mps2 = 0.0;
  double pitch_rad = 0.0, pitchdot_radps = 0.0, pitchddot_radps2 = 0.0;
  double arm_phase = 0.0;
};
SinusoidSample GlobalSinusoid(double t_s, double t_step_s, double t_ss_s, double z0_m, double a_z_m, double ti_to_rad,
                              double a_to_rad);

}  // namespace naowalk::walk
