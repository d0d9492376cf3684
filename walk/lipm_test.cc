#include "walk/lipm.h"

#include <gtest/gtest.h>

#include <cmath>

namespace naowalk::walk {
namespace {

// RK4 with 2000 sub-steps per tick has a global error ~1e-14 on these scales; the ZOH result
// must agree to well below a micrometre.
constexpr double kRk4Tolerance = 1e-10;
constexpr int kRk4SubSteps = 2000;

Eigen::Vector4d Rk4Tick(const LipmContinuous& c, const Eigen::Vector4d& x0, const Eigen::Vector2d& u, double dt) {
  Eigen::Vector4d x = x0;
  const double h = dt / kRk4SubSteps;
  auto f = [&](const Eigen::Vector4d& s) -> Eigen::Vector4d { return c.A * s + c.B * u; };
  for (int i = 0; i < kRk4SubSteps; ++i) {
    const Eigen::Vector4d k1 = f(x);
    const Eigen::Vector4d k2 = f(x + 0.5 * h * k1);
    const Eigen::Vector4d k3 = f(x + 0.5 * h * k2);
    const Eigen::Vector4d k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

TEST(WalkLipm, MatchesEquationLipmNew) {
  const TwoMassModel m = TwoMassFromGeometry(LegGeometry::ForRobotType(0));
  const LipmContinuous c = MakeLipm(m, 0.24, 0.3);
  const double alpha = m.alpha();
  const double beta = (0.24 + m.l_m) / 0.24;
  const double omega_sq = (kGravity + 0.3) / 0.24;
  EXPECT_NEAR(c.mu, (1 + alpha) / (1 + alpha * beta) * omega_sq, 1e-12);
  // xddot_c = mu (x_c + alpha l/(1+alpha) theta - p) - alpha beta l/(1+alpha beta) thetaddot
  const Eigen::Vector4d x(0.01, 0.2, 0.05, -0.3);
  const Eigen::Vector2d u(0.03, 1.5);
  const double xddot =
      c.mu * (x[0] + alpha * m.l_m / (1 + alpha) * x[2] - u[0]) - alpha * beta * m.l_m / (1 + alpha * beta) * u[1];
  EXPECT_NEAR((c.A * x + c.B * u)[1], xddot, 1e-12);
  EXPECT_GT(m.l_m, 0.1);
  EXPECT_LT(m.l_m, 0.2);
}

TEST(WalkLipm, ZohMatchesRk4OverOneTick) {
  const TwoMassModel m = TwoMassFromGeometry(LegGeometry::ForRobotType(0));
  const LipmContinuous c = MakeLipm(m, 0.24, 0.0);
  const LipmDiscrete d = DiscretizeZoh(c, kTickS);
  const Eigen::Vector4d x0(0.02, -0.1, 0.05, 0.4);
  const Eigen::Vector2d u(0.01, -2.0);
  const Eigen::Vector4d zoh = d.A * x0 + d.B * u;
  const Eigen::Vector4d rk4 = Rk4Tick(c, x0, u, kTickS);
  EXPECT_LT((zoh - rk4).cwiseAbs().maxCoeff(), kRk4Tolerance);
}

TEST(WalkLipm, ZohMatchesRk4OverManyTicksWithVaryingOmega) {
  const TwoMassModel m = TwoMassFromGeometry(LegGeometry::ForRobotType(0));
  Eigen::Vector4d x_zoh(0.0, 0.05, 0.02, 0.0);
  Eigen::Vector4d x_rk4 = x_zoh;
  constexpr double kZ0 = 0.24, kAz = 0.01, kStepS = 0.25;
  for (int k = 0; k < 100; ++k) {
    // z_c(t) = z_0 + A_z cos(2 pi t / T_step) sampled at the tick (eq:verticalCOM).
    const double t = k * kTickS;
    const double w = 2 * M_PI / kStepS;
    const double z = kZ0 + kAz * std::cos(w * t);
    const double zddot = -kAz * w * w * std::cos(w * t);
    const LipmContinuous c = MakeLipm(m, z, zddot);
    const Eigen::Vector2d u(0.02 * std::sin(3 * t), 0.5 * std::cos(5 * t));
    const LipmDiscrete d = DiscretizeZoh(c, kTickS);
    x_zoh = d.A * x_zoh + d.B * u;
    x_rk4 = Rk4Tick(c, x_rk4, u, kTickS);
    const double scale = std::max(1.0, x_rk4.cwiseAbs().maxCoeff());
    ASSERT_LT((x_zoh - x_rk4).cwiseAbs().maxCoeff() / scale, 1e-9) << "tick " << k;
  }
}

TEST(WalkLipm, ExpmPadeMatchesSeriesForLargeNorm) {
  Matrix6d M = Matrix6d::Zero();
  M(0, 1) = 3.0;
  M(1, 0) = 3.0;  // exp of [[0, a], [a, 0]] = [[cosh a, sinh a], [sinh a, cosh a]]
  M(2, 3) = -4.0;
  M(3, 2) = 4.0;  // rotation block
  const Matrix6d E = ExpmPade(M);
  EXPECT_NEAR(E(0, 0), std::cosh(3.0), 1e-12 * std::cosh(3.0));
  EXPECT_NEAR(E(0, 1), std::sinh(3.0), 1e-12 * std::cosh(3.0));
  EXPECT_NEAR(E(2, 2), std::cos(4.0), 1e-12);
  EXPECT_NEAR(E(3, 2), std::sin(4.0), 1e-12);
  EXPECT_NEAR(E(5, 5), 1.0, 1e-15);
}

}  // namespace
}  // namespace naowalk::walk
