#pragma once
// Two-mass linear inverted pendulum of the paper (eq:lipm_new, eq:statespace_alpha) and its
// exact zero-order-hold discretisation. One instance per horizontal plane (x and y are equal
// and independent). Units: m, s, rad.

#include <Eigen/Core>

#include "walk/leg_kinematics.h"

namespace naowalk::walk {

constexpr double kGravity = 9.81;  // m/s^2
constexpr double kTickS = 0.02;    // control period (s), SimSpark's cycle

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix42d = Eigen::Matrix<double, 4, 2>;

// Mass split of the two-mass model. How the numbers come from the SimSpark bodies
// (nao_simspark.md §1.2), see TwoMassFromGeometry:
//   m_c  = both legs (hip1, hip2, thigh, shank, ankle, foot) = 2.08 kg, lumped at the hip line;
//          x_c is the horizontal position of the hip midpoint ("pelvis"), z_c its height.
//   m_to = torso + neck + head + both arms = 2.5271 kg at the upper-body COM.
//   l    = height of the upper-body COM above the hip line with the arms hanging
//          (ShoulderPitch = pi/2), so z_to = z_c + l; lean_offset = how far that COM sits in
//          front of the hip midpoint at zero torso pitch (it shifts the effective angle).
struct TwoMassModel {
  double m_to_kg = kNaoUpperBodyMassKg;
  double m_c_kg = kNaoLegsMassKg;
  double l_m = 0.138;
  double lean_offset_m = 0.012;
  double alpha() const { return m_to_kg / m_c_kg; }  // alpha = m_to / m_c (eq:lipm_new)
};

// Derives the model from the geometry's mass table (arms hanging, head straight).
TwoMassModel TwoMassFromGeometry(const LegGeometry& geometry);

// Continuous model of eq:statespace_alpha, state x = [x_c, xdot_c, theta_to, thetadot_to],
// input u = [p (ZMP, m), thetaddot_to (rad/s^2)].
struct LipmContinuous {
  Eigen::Matrix4d A;
  Matrix42d B;
  double omega_sq = 0.0;  // omega^2 = (g + zddot_c) / z_c (1/s^2)
  double mu = 0.0;        // mu = (1 + alpha) / (1 + alpha beta) omega^2 (1/s^2)
  double beta = 0.0;      // beta = z_to / z_c
};

// Builds A and B at lower-body height z_c_m (m) and vertical acceleration zddot_c (m/s^2).
// z_c is clamped to >= 0.05 m and omega^2 to >= 0 so the tick path never divides by zero.
LipmContinuous MakeLipm(const TwoMassModel& model, double z_c_m, double zddot_c_mps2);

// Discrete model x_{k+1} = A x_k + B u_k for a zero-order-held input over dt.
struct LipmDiscrete {
  Eigen::Matrix4d A;
  Matrix42d B;
};

// Exact ZOH: exp([[A, B], [0, 0]] dt) = [[Ad, Bd], [0, I]], computed by ExpmPade.
LipmDiscrete DiscretizeZoh(const LipmContinuous& model, double dt_s);

// Matrix exponential of a 6x6 matrix: scaling and squaring with a [6/6] Pade approximant
// (scaled to 1-norm <= 0.5, truncation error below 1e-16 relative). Allocation free.
Matrix6d ExpmPade(const Matrix6d& M);

}  // namespace naowalk::walk
