#include "walk/lqg.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>

namespace naowalk::walk {
namespace {

// The brief's Riccati bound (relative residual).
constexpr double kRiccatiTolerance = 1e-9;
// After 100 s of closed loop the integral action must have removed the disturbance's offset.
constexpr double kSteadyStateTolerance = 1e-9;

struct Fixture {
  LipmDiscrete d;
  AugmentedModel aug;
  Matrix6d Q;
  Eigen::Matrix2d R;
};

Fixture MakeFixture() {
  Fixture f;
  const TwoMassModel m = TwoMassFromGeometry(LegGeometry::ForRobotType(0));
  f.d = DiscretizeZoh(MakeLipm(m, 0.24, 0.0), kTickS);
  f.aug = AugmentWithIntegrator(f.d, kTickS);
  Vector6d q;
  q << 2000, 20, 200, 2, 500, 50;
  f.Q = q.asDiagonal();
  f.R = Eigen::Vector2d(1.0, 1e-3).asDiagonal();
  return f;
}

TEST(WalkLqr, RiccatiResidualAndStableClosedLoop) {
  const Fixture f = MakeFixture();
  const LqrGains g = SolveDiscreteLqr(f.aug.A, f.aug.B, f.Q, f.R);
  std::printf("DARE residual %.3g after %d iterations\n", g.residual, g.iterations);
  EXPECT_LT(g.residual, kRiccatiTolerance);
  EXPECT_LT(RiccatiResidual(f.aug.A, f.aug.B, f.Q, f.R, g.P), kRiccatiTolerance);
  const Matrix6d closed = f.aug.A - f.aug.B * g.K;
  const auto eig = closed.eigenvalues();
  for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(eig[i]), 1.0) << eig[i];
  // P is symmetric positive definite.
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix6d>(g.P).eigenvalues().minCoeff(), 0.0);
}

TEST(WalkLqr, IntegratorRemovesConstantInputDisturbance) {
  const Fixture f = MakeFixture();
  const LqrGains g = SolveDiscreteLqr(f.aug.A, f.aug.B, f.Q, f.R);
  // Regulate to x_des = 0 while a constant ZMP bias and torso-torque bias act on the plant.
  const Eigen::Vector2d disturbance(0.01, 0.3);
  Vector6d z = Vector6d::Zero();
  for (int k = 0; k < 5000; ++k) {
    const Eigen::Vector2d u = -g.K * z;
    const Eigen::Vector4d x = f.d.A * z.head<4>() + f.d.B * (u + disturbance);
    z.tail<2>() += kTickS * MeasurementC() * z.head<4>();
    z.head<4>() = x;
  }
  EXPECT_LT(std::abs(z[0]), kSteadyStateTolerance);
  EXPECT_LT(std::abs(z[2]), kSteadyStateTolerance);
  // Without the integrator columns of K the offset stays.
  Matrix26d K_no_int = g.K;
  K_no_int.rightCols<2>().setZero();
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector2d u = -K_no_int.leftCols<4>() * x;
    x = f.d.A * x + f.d.B * (u + disturbance);
  }
  EXPECT_GT(std::abs(x[0]) + std::abs(x[2]), 1e-4);
}

TEST(WalkLqr, RejectsIndefiniteWeights) {
  const Fixture f = MakeFixture();
  Eigen::Matrix2d bad_R = f.R;
  bad_R(0, 0) = -1.0;
  EXPECT_THROW(SolveDiscreteLqr(f.aug.A, f.aug.B, f.Q, bad_R), std::invalid_argument);
}

TEST(WalkKalman, ConvergesToTrueStateWithoutNoise) {
  const Fixture f = MakeFixture();
  KalmanFilter kf(Eigen::Matrix4d::Identity() * 1e-6, Eigen::Matrix2d::Identity() * 1e-4,
                  Eigen::Vector4d(0.05, 0.0, 0.0, 0.0), Eigen::Matrix4d::Identity() * 0.01);
  Eigen::Vector4d x(0.0, 0.02, 0.01, 0.0);
  const Fixture g = f;
  const LqrGains lqr = SolveDiscreteLqr(g.aug.A, g.aug.B, g.Q, g.R);
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector2d u = -lqr.K.leftCols<4>() * x;
    x = f.d.A * x + f.d.B * u;
    kf.Predict(f.d, u);
    kf.Update(MeasurementC() * x);
  }
  EXPECT_LT((kf.x() - x).norm(), 1e-6);
}

}  // namespace
}  // namespace naowalk::walk
