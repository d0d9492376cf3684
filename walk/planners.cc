#include "walk/planners.h"

#include <algorithm>
#include <cmath>

namespace naowalk::walk {
namespace {

using geometry::WrapAngle;

// Cubic Hermite segment on [0, h] from (p0, m0) to (p1, m1), evaluated at s.
Sample1d Hermite(double p0, double m0, double p1, double m1, double h, double s) {
  const double u = s / h;
  const double u2 = u * u, u3 = u2 * u;
  Sample1d out;
  out.x = (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * h * m0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * h * m1;
  out.v =
      ((6 * u2 - 6 * u) * p0 + (3 * u2 - 4 * u + 1) * h * m0 + (-6 * u2 + 6 * u) * p1 + (3 * u2 - 2 * u) * h * m1) / h;
  out.a = ((12 * u - 6) * p0 + (6 * u - 4) * h * m0 + (-12 * u + 6) * p1 + (6 * u - 2) * h * m1) / (h * h);
  return out;
}

}  // namespace

Eigen::Vector2d ZmpReference(const Eigen::Vector2d& f_i, const Eigen::Vector2d& f_next, double t_s, double t_ss_s,
                             double t_ds_s) {
  if (t_s < t_ss_s) return f_i;
  if (t_ds_s > 0.0 && t_s < t_ss_s + t_ds_s) {
    return f_i + (f_next - f_i) * ((t_s - t_ss_s) / t_ds_s);
  }
  return f_next;
}

Sample1d ComPlan1d::Eval(double t_s) const {
  // eq:com_traj_x0xf
  const double den = std::sinh(omega * (t0 - tf));
  Sample1d s;
  const double a = omega * (t_s - t0), b = omega * (t_s - tf);
  s.x = r + ((r - xf) * std::sinh(a) + (x0 - r) * std::sinh(b)) / den;
  s.v = omega * ((r - xf) * std::cosh(a) + (x0 - r) * std::cosh(b)) / den;
  s.a = omega * omega * (s.x - r);
  return s;
}

Sample1d LipmRampContinuation(double x0, double v0, double r0, double rdot, double omega, double tau_s) {
  const double c = std::cosh(omega * tau_s), sh = std::sinh(omega * tau_s);
  Sample1d s;
  const double r = r0 + rdot * tau_s;
  s.x = r + (x0 - r0) * c + (v0 - rdot) / omega * sh;
  s.v = rdot + (x0 - r0) * omega * sh + (v0 - rdot) * c;
  s.a = omega * omega * (s.x - r);
  return s;
}

Sample1d SwingSpline1d::Eval(double t_s) const {
  // Clamped cubic spline on knots 0, h, 2h with end slopes 0: continuity of the second
  // derivative at the middle knot, m0 + 4 m_mid + m2 = 3 (y1 - y0) / h, gives
  // m_mid = 3 (y1 - y0) / (4 h) whatever the middle value; each half is a Hermite cubic.
  const double h = 0.5 * duration_s;
  const double m_mid = 3.0 * (y1 - y0) / (4.0 * h);
  const double t = std::clamp(t_s, 0.0, duration_s);
  if (t <= h) return Hermite(y0, 0.0, y_mid, m_mid, h, t);
  return Hermite(y_mid, m_mid, y1, 0.0, h, t - h);
}

Eigen::Vector4d SwingTrajectory::Eval(double t_s) const {
  Eigen::Vector4d out;
  const double dyaw = WrapAngle(target_W.yaw_rad - start_W.yaw_rad);
  const double start[2] = {start_W.x_m, start_W.y_m}, target[2] = {target_W.x_m, target_W.y_m};
  for (int i = 0; i < 2; ++i) {
    const SwingSpline1d s{start[i], 0.5 * (start[i] + target[i]), target[i], duration_s};
    out[i] = s.Eval(t_s).x;
  }
  const SwingSpline1d z{0.0, z_swing_m, 0.0, duration_s};
  out[2] = z.Eval(t_s).x;
  const SwingSpline1d yaw{0.0, 0.5 * dyaw, dyaw, duration_s};
  out[3] = start_W.yaw_rad + yaw.Eval(t_s).x;
  return out;
}

Eigen::Vector4d SwingTrajectory::Velocity(double t_s) const {
  Eigen::Vector4d out;
  const double dyaw = WrapAngle(target_W.yaw_rad - start_W.yaw_rad);
  const double start[2] = {start_W.x_m, start_W.y_m}, target[2] = {target_W.x_m, target_W.y_m};
  for (int i = 0; i < 2; ++i) {
    const SwingSpline1d s{start[i], 0.5 * (start[i] + target[i]), target[i], duration_s};
    out[i] = s.Eval(t_s).v;
  }
  out[2] = SwingSpline1d{0.0, z_swing_m, 0.0, duration_s}.Eval(t_s).v;
  out[3] = SwingSpline1d{0.0, 0.5 * dyaw, dyaw, duration_s}.Eval(t_s).v;
  return out;
}

SinusoidSample GlobalSinusoid(double t_s, double t_step_s, double t_ss_s, double z0_m, double a_z_m, double ti_to_rad,
                              double a_to_rad) {
  const double w = 2.0 * M_PI / t_step_s;
  const double phi = -M_PI * t_ss_s / t_step_s;
  SinusoidSample s;
  s.z_c_m = z0_m + a_z_m * std::cos(w * t_s + phi);
  s.zdot_c_mps = -a_z_m * w * std::sin(w * t_s + phi);
  s.zddot_c_mps2 = -a_z_m * w * w * std::cos(w * t_s + phi);
  s.pitch_rad = ti_to_rad + a_to_rad * std::sin(w * t_s);
  s.pitchdot_radps = a_to_rad * w * std::cos(w * t_s);
  s.pitchddot_radps2 = -a_to_rad * w * w * std::sin(w * t_s);
  s.arm_phase = -std::cos(M_PI * t_s / t_step_s);
  return s;
}

}  // namespace naowalk::walk
