#pragma once
// LQG low-level controller of the paper ("Low Level Controller"): a discrete Kalman filter on
// the two-mass LIPM (walk/lipm.h) and a discrete LQR with integral action. One instance per
// horizontal plane. State x = [x_c (m), xdot_c (m/s), theta_to (rad), thetadot_to (rad/s)],
// input u = [p (ZMP, m), thetaddot_to (rad/s^2)], measurement y = C x = [x_c, theta_to].

#include <Eigen/Core>

#include "walk/lipm.h"

namespace naowalk::walk {

using Matrix24d = Eigen::Matrix<double, 2, 4>;
using Matrix26d = Eigen::Matrix<double, 2, 6>;
using Matrix62d = Eigen::Matrix<double, 6, 2>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// Measured outputs: the lower-body position x_c and the torso angle theta_to.
Matrix24d MeasurementC();

// Integral-augmented discrete model on z = [x - x_des (4); x_i (2)], x_i the running integral
// (m s, rad s) of the measured-output error C (x - x_des):
//   A_aug = [[A, 0], [dt C, I]],  B_aug = [[B], [0]].
struct AugmentedModel {
  Matrix6d A;
  Matrix62d B;
};
AugmentedModel AugmentWithIntegrator(const LipmDiscrete& model, double dt_s);

// Result of a discrete LQR design: u = -K z minimises sum z'Q z + u'R u.
struct LqrGains {
  Matrix26d K = Matrix26d::Zero();
  Matrix6d P = Matrix6d::Zero();  // stabilising solution of the DARE
  double residual = 0.0;          // ||A'PA - P - A'PB (R + B'PB)^-1 B'PA + Q||_F / max(1, ||P||_F)
  int iterations = 0;
  bool converged = false;
};

// Solves the discrete algebraic Riccati equation by the structured doubling algorithm
// (quadratic convergence), polished by Riccati-difference iterations, and returns K, P and the
// relative residual. Q must be symmetric positive semi-definite, R positive definite; throws
// std::invalid_argument otherwise or when (A, B) is not stabilisable (no convergence).
LqrGains SolveDiscreteLqr(const Matrix6d& A, const Matrix62d& B, const Matrix6d& Q, const Eigen::Matrix2d& R);

// Relative DARE residual of P (see LqrGains::residual).
double RiccatiResidual(const Matrix6d& A, const Matrix62d& B, const Matrix6d& Q, const Eigen::Matrix2d& R,
                       const Matrix6d& P);

// Discrete Kalman filter x_{k+1} = A x_k + B u_k + w, y_k = C x_k + v, w ~ N(0, W),
// v ~ N(0, V). Allocation free; never throws.
class KalmanFilter {
 public:
  // W: process covariance (4x4), V: measurement covariance (2x2), x0 and P0: initial estimate.
  KalmanFilter(const Eigen::Matrix4d& W, const Eigen::Matrix2d& V, const Eigen::Vector4d& x0,
               const Eigen::Matrix4d& P0);

  // Time update with the model: x = A x + B u, P = A P A' + W.
  void Predict(const LipmDiscrete& model, const Eigen::Vector2d& u);
  // Time update with an externally propagated prior mean (the engine's commanded state),
  // P = A P A' + W.
  void PredictWithMean(const LipmDiscrete& model, const Eigen::Vector4d& prior_mean);
  // Measurement update with y = [x_c, theta_to] (Joseph form, stays symmetric PSD).
  void Update(const Eigen::Vector2d& y);
  void Reset(const Eigen::Vector4d& x0, const Eigen::Matrix4d& P0);

  const Eigen::Vector4d& x() const { return x_; }
  const Eigen::Matrix4d& P() const { return P_; }

 private:
  Eigen::Matrix4d W_;
  Eigen::Matrix2d V_;
  Eigen::Vector4d x_;
  Eigen::Matrix4d P_;
};

// Diagonal LQR weights on z = [x_c, xdot_c, theta, thetadot, int x_c, int theta] and
// u = [p, thetaddot].
struct LqrWeights {
  Vector6d q_diag;
  Eigen::Vector2d r_diag;
};

}  // namespace naowalk::walk
