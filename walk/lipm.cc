#include "walk/lipm.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace naowalk::walk {

TwoMassModel TwoMassFromGeometry(const LegGeometry& geometry) {
  JointVector q{};
  q[Index(Joint::kLShoulderPitch)] = M_PI / 2;
  q[Index(Joint::kRShoulderPitch)] = M_PI / 2;
  const Eigen::Vector3d upper = UpperBodyComInTorso(geometry, q);
  const Eigen::Vector3d hip_mid(geometry.p_T_hip.x(), 0.0, geometry.p_T_hip.z());
  TwoMassModel m;
  m.l_m = upper.z() - hip_mid.z();
  m.lean_offset_m = upper.x() - hip_mid.x();
  return m;
}

LipmContinuous MakeLipm(const TwoMassModel& model, double z_c_m, double zddot_c_mps2) {
  const double z_c = std::max(z_c_m, 0.05);
  const double z_to = z_c + model.l_m;
  const double alpha = model.alpha();
  LipmContinuous c;
  c.beta = z_to / z_c;
  c.omega_sq = std::max((kGravity + zddot_c_mps2) / z_c, 0.0);
  c.mu = (1.0 + alpha) / (1.0 + alpha * c.beta) * c.omega_sq;
  // eq:statespace_alpha
  c.A.setZero();
  c.A(0, 1) = 1.0;
  c.A(1, 0) = c.mu;
  c.A(1, 2) = c.mu * alpha * model.l_m / (1.0 + alpha);
  c.A(2, 3) = 1.0;
  c.B.setZero();
  c.B(1, 0) = -c.mu;
  c.B(1, 1) = -alpha * c.beta * model.l_m / (1.0 + alpha * c.beta);
  c.B(3, 1) = 1.0;
  return c;
}

LipmDiscrete DiscretizeZoh(const LipmContinuous& model, double dt_s) {
  Matrix6d M = Matrix6d::Zero();
  M.topLeftCorner<4, 4>() = model.A * dt_s;
  M.topRightCorner<4, 2>() = model.B * dt_s;
  const Matrix6d E = ExpmPade(M);
  LipmDiscrete d;
  d.A = E.topLeftCorner<4, 4>();
  d.B = E.topRightCorner<4, 2>();
  return d;
}

Matrix6d ExpmPade(const Matrix6d& M) {
  // [6/6] Pade coefficients c_k = (2q-k)! q! / ((2q)! k! (q-k)!), q = 6.
  constexpr double c[7] = {1.0, 1.0 / 2.0, 5.0 / 44.0, 1.0 / 66.0, 1.0 / 792.0, 1.0 / 15840.0, 1.0 / 665280.0};
  const double norm = M.cwiseAbs().colwise().sum().maxCoeff();
  int squarings = 0;
  if (norm > 0.5) squarings = std::min(60, static_cast<int>(std::ceil(std::log2(norm / 0.5))));
  const Matrix6d X = M * std::ldexp(1.0, -squarings);
  Matrix6d N = Matrix6d::Identity();
  Matrix6d D = Matrix6d::Identity();
  Matrix6d P = Matrix6d::Identity();
  for (int k = 1; k <= 6; ++k) {
    P = P * X;
    N += c[k] * P;
    D += ((k % 2 == 0) ? c[k] : -c[k]) * P;
  }
  Matrix6d E = D.partialPivLu().solve(N);
  for (int s = 0; s < squarings; ++s) E = E * E;
  return E;
}

}  // namespace naowalk::walk
