#include "walk/leg_kinematics.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

namespace naowalk::walk {
namespace {

// FK(IK(pose)) must reproduce a reachable pose to this (m, rad): the brief's requirement.
constexpr double kIkTolerance = 1e-9;
// Hand-derived zero-pose numbers are quoted to 0.1 mm in nao_simspark.md §1.4.
constexpr double kTableTolerance = 1e-4;

// Random poses whose Jacobian is this close to singular are skipped: there IK is ill-posed
// (a 1e-9 pose error does not pin the angles) and the solver may legitimately stall.
constexpr double kMinSingularValue = 1e-3;

double RotationError(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(Eigen::Matrix3d(a * b.transpose())).angle();
}

// Smallest singular value of the finite-difference pose Jacobian at q.
double MinSingularValue(const LegGeometry& g, Foot foot, const LegAngles& q) {
  constexpr double kStep = 1e-7;
  const Pose3 t = LegForwardKinematics(g, foot, q);
  Eigen::Matrix<double, 6, 6> J;
  for (int j = 0; j < 6; ++j) {
    LegAngles qq = q;
    qq[j] += kStep;
    const Pose3 p = LegForwardKinematics(g, foot, qq);
    J.block<3, 1>(0, j) = (p.p - t.p) / kStep;
    const Eigen::AngleAxisd aa(Eigen::Matrix3d(p.R * t.R.transpose()));
    J.block<3, 1>(3, j) = aa.angle() * aa.axis() / kStep;
  }
  return Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>>(J).singularValues()[5];
}

TEST(WalkLegKinematics, ZeroPoseSoleHeightPerType) {
  const double expected[5] = {0.385, 0.42164, 0.385, 0.44074, 0.385};
  for (int type = 0; type < 5; ++type) {
    const LegGeometry g = LegGeometry::ForRobotType(type);
    for (Foot foot : {Foot::kLeft, Foot::kRight}) {
      const Pose3 sole = LegForwardKinematics(g, foot, LegAngles{});
      EXPECT_NEAR(sole.p.z(), -expected[type], 1e-5) << "type " << type;
      EXPECT_NEAR(std::abs(sole.p.y()), g.p_T_hip.y(), 1e-12);
      EXPECT_TRUE(sole.R.isApprox(Eigen::Matrix3d::Identity()));
    }
    EXPECT_NEAR(g.StandingHeight(), expected[type], 1e-5);
  }
}

TEST(WalkLegKinematics, ZeroPoseComMatchesTable) {
  const JointVector zero{};
  const Eigen::Vector3d c0 = RobotComInTorso(LegGeometry::ForRobotType(0), zero);
  EXPECT_NEAR(c0.x(), 0.0163, kTableTolerance);
  EXPECT_NEAR(c0.y(), 0.0, 1e-12);
  EXPECT_NEAR(c0.z(), -0.0788, kTableTolerance);
  const Eigen::Vector3d c1 = RobotComInTorso(LegGeometry::ForRobotType(1), zero);
  EXPECT_NEAR(c1.x(), 0.0200, kTableTolerance);
  EXPECT_NEAR(c1.z(), -0.0880, kTableTolerance);
  const Eigen::Vector3d c3 = RobotComInTorso(LegGeometry::ForRobotType(3), zero);
  EXPECT_NEAR(c3.x(), 0.0220, kTableTolerance);
  EXPECT_NEAR(c3.z(), -0.0928, kTableTolerance);
  const Eigen::Vector3d c4 = RobotComInTorso(LegGeometry::ForRobotType(4), zero);
  EXPECT_NEAR(c4.x(), 0.0155, kTableTolerance);
  EXPECT_NEAR(c4.z(), -0.0789, kTableTolerance);
}

TEST(WalkLegKinematics, JointAxesSigns) {
  const LegGeometry g = LegGeometry::ForRobotType(0);
  // Knee flexion positive moves the foot backward; HipPitch negative swings it forward;
  // left HipRoll positive moves the left foot outward (+y).
  LegAngles q{};
  q[3] = 0.5;
  EXPECT_LT(LegForwardKinematics(g, Foot::kLeft, q).p.x(), 0.0);
  q = LegAngles{};
  q[2] = -0.5;
  EXPECT_GT(LegForwardKinematics(g, Foot::kLeft, q).p.x(), 0.1);
  q = LegAngles{};
  q[1] = 0.3;
  EXPECT_GT(LegForwardKinematics(g, Foot::kLeft, q).p.y(), 0.1);
  // Mirror symmetry: equal HipYawPitch on both legs yields mirrored feet.
  q = {-0.4, 0.1, -0.3, 0.6, -0.2, -0.1};
  LegAngles qr = q;
  qr[1] = -q[1];
  qr[5] = -q[5];
  const Pose3 l = LegForwardKinematics(g, Foot::kLeft, q);
  const Pose3 r = LegForwardKinematics(g, Foot::kRight, qr);
  EXPECT_NEAR(l.p.y(), -r.p.y(), 1e-12);
  EXPECT_NEAR(l.p.x(), r.p.x(), 1e-12);
  EXPECT_NEAR(l.p.z(), r.p.z(), 1e-12);
}

TEST(WalkLegKinematics, ForRobotTypeRejectsBadType) {
  EXPECT_THROW(LegGeometry::ForRobotType(5), std::invalid_argument);
  EXPECT_THROW(LegGeometry::ForRobotType(-1), std::invalid_argument);
}

TEST(WalkLegKinematics, IkInvertsFkOnRandomReachablePoses) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr int kPosesPerCase = 1000;
  int total = 0;
  int skipped = 0;
  double worst = 0.0;
  for (int type = 0; type < 5; ++type) {
    const LegGeometry g = LegGeometry::ForRobotType(type);
    for (Foot foot : {Foot::kLeft, Foot::kRight}) {
      const LegAngles lo = g.QMin(foot);
      const LegAngles hi = g.QMax(foot);
      for (int i = 0; i < kPosesPerCase; ++i) {
        LegAngles q;
        for (int j = 0; j < 6; ++j) q[j] = lo[j] + (hi[j] - lo[j]) * unit(rng);
        if (MinSingularValue(g, foot, q) < kMinSingularValue) {
          ++skipped;
          continue;
        }
        const Pose3 target = LegForwardKinematics(g, foot, q);
        const LegIkResult ik = LegInverseKinematics(g, foot, target);
        const Pose3 back = LegForwardKinematics(g, foot, ik.q);
        const double err = std::max((back.p - target.p).norm(), RotationError(back.R, target.R));
        worst = std::max(worst, err);
        EXPECT_TRUE(ik.reachable) << "type " << type << " pose " << i << " err " << err;
        EXPECT_LT(err, kIkTolerance) << "type " << type << " pose " << i;
        ++total;
      }
    }
  }
  std::printf("IK round trip: %d poses, worst error %.3g (%d near-singular skipped)\n", total, worst, skipped);
  EXPECT_LT(skipped, total / 100);
}

TEST(WalkLegKinematics, UnreachableTargetsFlaggedAndFinite) {
  const LegGeometry g = LegGeometry::ForRobotType(0);
  Pose3 far;
  far.p = Eigen::Vector3d(0.0, 0.055, -0.6);  // beyond the straight leg
  const LegIkResult ik = LegInverseKinematics(g, Foot::kLeft, far);
  EXPECT_FALSE(ik.reachable);
  for (double v : ik.q) EXPECT_TRUE(std::isfinite(v));
  // The nearest reachable pose is the straight leg pointing at the target.
  const Pose3 reached = LegForwardKinematics(g, Foot::kLeft, ik.q);
  EXPECT_LT(reached.p.z(), -0.37);

  Pose3 nan_pose;
  nan_pose.p = Eigen::Vector3d(std::nan(""), 0.0, -0.3);
  const LegIkResult ik_nan = LegInverseKinematics(g, Foot::kRight, nan_pose);
  EXPECT_FALSE(ik_nan.reachable);
  for (double v : ik_nan.q) EXPECT_TRUE(std::isfinite(v));

  // A foot yawed far beyond HipYawPitch's range: the solution clamps at the limit.
  Pose3 twisted;
  twisted.p = Eigen::Vector3d(0.02, 0.055, -0.3);
  twisted.R = AxisRotation(Eigen::Vector3d::UnitZ(), -1.5);
  const LegIkResult ik_tw = LegInverseKinematics(g, Foot::kLeft, twisted);
  EXPECT_FALSE(ik_tw.reachable);
  EXPECT_TRUE(ik_tw.clamped);
  const LegAngles lo = g.QMin(Foot::kLeft), hi = g.QMax(Foot::kLeft);
  for (int j = 0; j < 6; ++j) {
    EXPECT_GE(ik_tw.q[j], lo[j]);
    EXPECT_LE(ik_tw.q[j], hi[j]);
  }
}

}  // namespace
}  // namespace naowalk::walk
