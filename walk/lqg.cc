#include "walk/lqg.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

namespace naowalk::walk {
namespace {

constexpr int kMaxDoublingSteps = 60;
constexpr int kMaxPolishSteps = 200000;
constexpr double kDoublingTolerance = 1e-14;
constexpr double kTargetResidual = 1e-12;

// One Riccati-difference step P <- A'PA - A'PB (R + B'PB)^-1 B'PA + Q.
Matrix6d RiccatiStep(const Matrix6d& A, const Matrix62d& B, const Matrix6d& Q, const Eigen::Matrix2d& R,
                     const Matrix6d& P) {
  const Eigen::Matrix2d S = R + B.transpose() * P * B;
  const Matrix26d BtPA = B.transpose() * P * A;
  const Matrix6d next = A.transpose() * P * A - BtPA.transpose() * S.ldlt().solve(BtPA) + Q;
  return 0.5 * (next + next.transpose());
}

}  // namespace

Matrix24d MeasurementC() {
  Matrix24d C = Matrix24d::Zero();
  C(0, 0) = 1.0;
  C(1, 2) = 1.0;
  return C;
}

AugmentedModel AugmentWithIntegrator(const LipmDiscrete& model, double dt_s) {
  AugmentedModel m;
  m.A.setZero();
  m.A.topLeftCorner<4, 4>() = model.A;
  m.A.bottomLeftCorner<2, 4>() = dt_s * MeasurementC();
  m.A.bottomRightCorner<2, 2>().setIdentity();
  m.B.setZero();
  m.B.topRows<4>() = model.B;
  return m;
}

double RiccatiResidual(const Matrix6d& A, const Matrix62d& B, const Matrix6d& Q, const Eigen::Matrix2d& R,
                       const Matrix6d& P) {
  const Matrix6d res = RiccatiStep(A, B, Q, R, P) - P;
  return res.norm() / std::max(1.0, P.norm());
}

LqrGains SolveDiscreteLqr(const Matrix6d& A, const Matrix62d& B, const Matrix6d& Q, const Eigen::Matrix2d& R) {
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !R.allFinite()) {
    throw std::invalid_argument("SolveDiscreteLqr: A, B, Q, R: expected finite, got NaN/inf");
  }
  if ((Q - Q.transpose()).norm() > 1e-12 * std::max(1.0, Q.norm()) ||
      Eigen::SelfAdjointEigenSolver<Matrix6d>(Q).eigenvalues().minCoeff() < -1e-12) {
    throw std::invalid_argument("SolveDiscreteLqr: Q: expected symmetric positive semi-definite");
  }
  if ((R - R.transpose()).norm() > 1e-12 * std::max(1.0, R.norm()) ||
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(R).eigenvalues().minCoeff() <= 0.0) {
    throw std::invalid_argument("SolveDiscreteLqr: R: expected symmetric positive definite");
  }
  // Structured doubling (Chu, Fan, Lin 2005): A_k+1 = A_k (I + G_k H_k)^-1 A_k,
  // G_k+1 = G_k + A_k (I + G_k H_k)^-1 G_k A_k', H_k+1 = H_k + A_k' H_k (I + G_k H_k)^-1 A_k;
  // H_k converges quadratically to P.
  Matrix6d Ak = A;
  Matrix6d G = B * R.ldlt().solve(B.transpose());
  Matrix6d H = Q;
  LqrGains out;
  for (int k = 0; k < kMaxDoublingSteps; ++k) {
    const Eigen::PartialPivLU<Matrix6d> W(Matrix6d::Identity() + G * H);
    const Matrix6d WinvA = W.solve(Ak);
    const Matrix6d WinvG = W.solve(G);
    const Matrix6d H_next = H + Ak.transpose() * H * WinvA;
    const Matrix6d G_next = G + Ak * WinvG * Ak.transpose();
    Ak = Ak * WinvA;
    const double change = (H_next - H).norm() / std::max(1.0, H_next.norm());
    H = 0.5 * (H_next + H_next.transpose());
    G = 0.5 * (G_next + G_next.transpose());
    out.iterations = k + 1;
    if (!H.allFinite()) break;
    if (change < kDoublingTolerance) break;
  }
  Matrix6d P = H.allFinite() ? H : Q;
  // Polish (or, if doubling failed, solve) with the Riccati difference equation.
  double residual = RiccatiResidual(A, B, Q, R, P);
  for (int k = 0; k < kMaxPolishSteps && !(residual < kTargetResidual); ++k) {
    P = RiccatiStep(A, B, Q, R, P);
    residual = RiccatiResidual(A, B, Q, R, P);
    ++out.iterations;
  }
  const Eigen::Matrix2d S = R + B.transpose() * P * B;
  out.K = S.ldlt().solve(B.transpose() * P * A);
  out.P = P;
  out.residual = residual;
  const Matrix6d closed = A - B * out.K;
  const double radius = closed.eigenvalues().cwiseAbs().maxCoeff();
  out.converged = std::isfinite(residual) && residual < 1e-9 && radius < 1.0;
  if (!out.converged) {
    throw std::invalid_argument(
        "SolveDiscreteLqr: (A, B, Q, R): expected a stabilisable, detectable pair, got DARE "
        "residual " +
        std::to_string(residual) + " and closed-loop spectral radius " + std::to_string(radius));
  }
  return out;
}

KalmanFilter::KalmanFilter(const Eigen::Matrix4d& W, const Eigen::Matrix2d& V, const Eigen::Vector4d& x0,
                           const Eigen::Matrix4d& P0)
    : W_(W), V_(V), x_(x0), P_(P0) {}

void KalmanFilter::Predict(const LipmDiscrete& model, const Eigen::Vector2d& u) {
  PredictWithMean(model, model.A * x_ + model.B * u);
}

void KalmanFilter::PredictWithMean(const LipmDiscrete& model, const Eigen::Vector4d& prior_mean) {
  x_ = prior_mean;
  P_ = model.A * P_ * model.A.transpose() + W_;
  P_ = 0.5 * (P_ + P_.transpose());
}

void KalmanFilter::Update(const Eigen::Vector2d& y) {
  const Matrix24d C = MeasurementC();
  const Eigen::Matrix2d S = C * P_ * C.transpose() + V_;
  // Kalman gain L = P C' S^-1, via a factorisation of S.
  const Eigen::Matrix<double, 4, 2> L = S.ldlt().solve(C * P_).transpose();
  x_ += L * (y - C * x_);
  const Eigen::Matrix4d I_LC = Eigen::Matrix4d::Identity() - L * C;
  P_ = I_LC * P_ * I_LC.transpose() + L * V_ * L.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
}

void KalmanFilter::Reset(const Eigen::Vector4d& x0, const Eigen::Matrix4d& P0) {
  x_ = x0;
  P_ = P0;
}

}  // namespace naowalk::walk
