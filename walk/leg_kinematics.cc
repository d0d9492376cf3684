#include "walk/leg_kinematics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace naowalk::walk {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kInvSqrt2 = 0.70710678118654752440;
// IK stops when the weighted pose error is below this (m and rad); FK(IK) is then far inside
// the 1e-9 "reachable" tolerance.
constexpr double kIkConvergedError = 1e-13;
constexpr double kIkReachableError = 1e-9;
constexpr int kIkMaxIterations = 100;
constexpr double kIkMinRelativeProgress = 1e-4;

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

Eigen::Matrix3d Rx(double a) { return AxisRotation(Eigen::Vector3d::UnitX(), a); }
Eigen::Matrix3d Ry(double a) { return AxisRotation(Eigen::Vector3d::UnitY(), a); }

Eigen::Vector3d Mirror(const Eigen::Vector3d& v, Foot foot) {
  return foot == Foot::kLeft ? v : Eigen::Vector3d(v.x(), -v.y(), v.z());
}

Eigen::Vector3d HipYawPitchAxis(Foot foot) {
  return foot == Foot::kLeft ? Eigen::Vector3d(0.0, kInvSqrt2, -kInvSqrt2) : Eigen::Vector3d(0.0, kInvSqrt2, kInvSqrt2);
}

// Joint frames of one leg chain: joint positions o and axes w in T, plus the sole pose.
struct LegChain {
  std::array<Eigen::Vector3d, 6> o;
  std::array<Eigen::Vector3d, 6> w;
  std::array<Eigen::Matrix3d, 7> R;  // R[j] = orientation before joint j; R[6] = sole
  Eigen::Vector3d knee, ankle, roll, sole;
};

LegChain ComputeChain(const LegGeometry& g, Foot foot, const LegAngles& q) {
  LegChain c;
  const Eigen::Vector3d hip = g.HipAnchor(foot);
  const Eigen::Vector3d a0 = HipYawPitchAxis(foot);
  c.R[0].setIdentity();
  c.o[0] = hip;
  c.w[0] = a0;
  c.R[1] = AxisRotation(a0, q[0]);
  c.o[1] = hip;
  c.w[1] = c.R[1].col(0);
  c.R[2] = c.R[1] * Rx(q[1]);
  c.o[2] = hip;
  c.w[2] = c.R[2].col(1);
  c.R[3] = c.R[2] * Ry(q[2]);
  c.knee = hip + c.R[3] * Mirror(g.hip_to_knee, foot);
  c.o[3] = c.knee;
  c.w[3] = c.R[3].col(1);
  c.R[4] = c.R[3] * Ry(q[3]);
  c.ankle = c.knee + c.R[4] * Mirror(g.knee_to_ankle, foot);
  c.o[4] = c.ankle;
  c.w[4] = c.R[4].col(1);
  c.R[5] = c.R[4] * Ry(q[4]);
  c.roll = c.ankle + c.R[5] * Mirror(g.ankle_to_roll, foot);
  c.o[5] = c.roll;
  c.w[5] = c.R[5].col(0);
  c.R[6] = c.R[5] * Rx(q[5]);
  c.sole = c.roll + c.R[6] * Mirror(g.roll_to_sole, foot);
  return c;
}

// Pose error [position; rotation vector] from the current to the target sole pose, in T.
Vector6d PoseError(const Pose3& target, const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  Vector6d e;
  e.head<3>() = target.p - p;
  const Eigen::AngleAxisd aa(Eigen::Matrix3d(target.R * R.transpose()));
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

LegAngles Clamp(const LegAngles& q, const LegAngles& lo, const LegAngles& hi, bool* clamped) {
  LegAngles out = q;
  for (int i = 0; i < 6; ++i) {
    const double v = std::clamp(q[i], lo[i], hi[i]);
    if (v != q[i] && clamped != nullptr) *clamped = true;
    out[i] = v;
  }
  return out;
}

// Closed-form guess that ignores the 5 mm knee and ankle offsets (exact for a planar
// thigh-shank triangle with the ankle roll anchor folded into the ankle pitch anchor).
LegAngles AnalyticGuess(const LegGeometry& g, Foot foot, const Pose3& t) {
  const Eigen::Vector3d p_roll = t.p - t.R * Mirror(g.roll_to_sole, foot);
  const Eigen::Vector3d p_ankle = p_roll - t.R * Mirror(g.ankle_to_roll, foot);
  const Eigen::Vector3d d = g.HipAnchor(foot) - p_ankle;  // ankle -> hip, in T
  const Eigen::Vector3d d_F = t.R.transpose() * d;        // ... in the foot frame
  const double l1 = g.hip_to_knee.norm();
  const double l2 = g.knee_to_ankle.norm();
  const double dist = std::clamp(d.norm(), std::abs(l1 - l2) + 1e-6, l1 + l2 - 1e-9);
  const double knee_inner = std::acos(std::clamp((l1 * l1 + l2 * l2 - dist * dist) / (2 * l1 * l2), -1.0, 1.0));
  const double gamma = std::acos(std::clamp((l2 * l2 + dist * dist - l1 * l1) / (2 * l2 * dist), -1.0, 1.0));
  LegAngles q{};
  q[3] = M_PI - knee_inner;
  q[5] = std::atan2(d_F.y(), d_F.z());
  q[4] = -(std::atan2(d_F.x(), std::hypot(d_F.y(), d_F.z())) + gamma);
  // R_hip = R(a0,q0) Rx(q1) Ry(q2); rotated by -+45 deg about x it is Rz(psi) Rx(phi) Ry(theta).
  const Eigen::Matrix3d R_hip = t.R * Rx(-q[5]) * Ry(-q[4] - q[3]);
  const double tilt = foot == Foot::kLeft ? -M_PI / 4 : M_PI / 4;
  const Eigen::Matrix3d M = Rx(tilt) * R_hip;
  const double psi = std::atan2(-M(0, 1), M(1, 1));
  const double phi = std::atan2(M(2, 1), std::hypot(M(0, 1), M(1, 1)));
  const double theta = std::atan2(-M(2, 0), M(2, 2));
  q[0] = foot == Foot::kLeft ? -psi : psi;
  q[1] = foot == Foot::kLeft ? phi + M_PI / 4 : phi - M_PI / 4;
  q[2] = theta;
  return q;
}

// Damped Gauss-Newton (Levenberg-Marquardt) on the 6-vector pose error from *q, projected onto
// the joint box after every step. Returns the final squared error; *e receives the error.
double Refine(const LegGeometry& geometry, Foot foot, const Pose3& sole_T, const LegAngles& lo, const LegAngles& hi,
              LegAngles* q_io, Vector6d* e_out) {
  LegAngles q = *q_io;
  LegChain c = ComputeChain(geometry, foot, q);
  Vector6d e = PoseError(sole_T, c.sole, c.R[6]);
  double cost = e.squaredNorm();
  double lambda = 1e-9;
  for (int it = 0; it < kIkMaxIterations && std::sqrt(cost) > kIkConvergedError; ++it) {
    Matrix6d J;
    for (int j = 0; j < 6; ++j) {
      J.block<3, 1>(0, j) = c.w[j].cross(c.sole - c.o[j]);
      J.block<3, 1>(3, j) = c.w[j];
    }
    const Matrix6d JtJ = J.transpose() * J;
    const Vector6d Jte = J.transpose() * e;
    bool improved = false;
    bool stalled = false;
    for (int attempt = 0; attempt < 20 && !improved; ++attempt) {
      Matrix6d H = JtJ;
      H.diagonal().array() += lambda * (1.0 + JtJ.diagonal().array());
      const Vector6d dq = H.ldlt().solve(Jte);
      LegAngles q_new;
      for (int j = 0; j < 6; ++j) q_new[j] = q[j] + dq[j];
      q_new = Clamp(q_new, lo, hi, nullptr);
      const LegChain c_new = ComputeChain(geometry, foot, q_new);
      const Vector6d e_new = PoseError(sole_T, c_new.sole, c_new.R[6]);
      const double cost_new = e_new.squaredNorm();
      if (std::isfinite(cost_new) && cost_new < cost) {
        // Creeping along a boundary of the workspace (unreachable target): give up early.
        if (cost - cost_new < kIkMinRelativeProgress * cost && cost > kIkReachableError * kIkReachableError) {
          stalled = true;
        }
        q = q_new;
        c = c_new;
        e = e_new;
        cost = cost_new;
        lambda = std::max(lambda * 0.1, 1e-15);
        improved = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved || stalled) break;  // local minimum: nearest reachable pose from this seed
  }
  *q_io = q;
  *e_out = e;
  return cost;
}

bool AllFinite(const Pose3& t) { return t.p.allFinite() && t.R.allFinite(); }

}  // namespace

Eigen::Matrix3d AxisRotation(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

LegGeometry LegGeometry::ForRobotType(int type) {
  if (type < 0 || type > 4) {
    throw std::invalid_argument(
        "LegGeometry::ForRobotType: robot_type: expected an integer in "
        "[0, 4], got " +
        std::to_string(type));
  }
  LegGeometry g;
  g.robot_type = type;
  g.q_min = {-90 * kDeg, -25 * kDeg, -100 * kDeg, -1 * kDeg, -75 * kDeg, -45 * kDeg};
  g.q_max = {1 * kDeg, 45 * kDeg, 25 * kDeg, 130 * kDeg, 45 * kDeg, 25 * kDeg};
  switch (type) {
    case 1:
      g.hip_to_knee.z() = -0.13832;
      g.knee_to_ankle.z() = -0.11832;
      g.thigh_com.z() = -0.05832;
      g.elbow_x_m = 0.12664;
      break;
    case 3:
      g.p_T_hip.y() = 0.072954143;
      g.hip_to_knee.z() = -0.147868424;
      g.knee_to_ankle.z() = -0.127868424;
      g.thigh_com.z() = -0.067868424;
      g.elbow_x_m = 0.145736848;
      break;
    case 4:
      g.ankle_to_roll = Eigen::Vector3d(-0.017758828, 0.0, -0.005);  // half the toe length back
      g.has_toe = true;
      break;
    default: break;
  }
  return g;
}

Eigen::Vector3d LegGeometry::HipAnchor(Foot foot) const { return Mirror(p_T_hip, foot); }

LegAngles LegGeometry::QMin(Foot foot) const {
  if (foot == Foot::kLeft) return q_min;
  LegAngles q = q_min;
  q[1] = -q_max[1];
  q[5] = -q_max[5];
  return q;
}

LegAngles LegGeometry::QMax(Foot foot) const {
  if (foot == Foot::kLeft) return q_max;
  LegAngles q = q_max;
  q[1] = -q_min[1];
  q[5] = -q_min[5];
  return q;
}

double LegGeometry::StandingHeight() const {
  return -(p_T_hip.z() + hip_to_knee.z() + knee_to_ankle.z() + ankle_to_roll.z() + roll_to_sole.z());
}

Pose3 LegForwardKinematics(const LegGeometry& geometry, Foot foot, const LegAngles& q) {
  const LegChain c = ComputeChain(geometry, foot, q);
  Pose3 pose;
  pose.p = c.sole;
  pose.R = c.R[6];
  return pose;
}

LegIkResult LegInverseKinematics(const LegGeometry& geometry, Foot foot, const Pose3& sole_T) {
  const LegAngles lo = geometry.QMin(foot);
  const LegAngles hi = geometry.QMax(foot);
  LegIkResult result;
  if (!AllFinite(sole_T)) {
    result.q = Clamp(LegAngles{}, lo, hi, nullptr);
    result.reachable = false;
    return result;
  }
  const LegAngles guess = AnalyticGuess(geometry, foot, sole_T);
  // The analytic guess converges for almost every target; near joint limits or on a wrong
  // branch the refinement can stall, so a few fixed alternative seeds (HipYawPitch spread over
  // its range, the roll joints centred) are tried in turn and the best solution kept.
  constexpr int kSeedCount = 11;
  const double hyp_seeds[kSeedCount] = {0.0, 0.0, -0.3, -0.7, -1.1, -1.5, -0.15, -0.5, -0.9, -1.3, 0.0};
  LegAngles q{};
  Vector6d e = Vector6d::Constant(1e9);
  double cost = e.squaredNorm();
  // Beyond the stretched leg no other seed can help.
  const Eigen::Vector3d p_ankle = sole_T.p - sole_T.R * (geometry.roll_to_sole + geometry.ankle_to_roll);
  const bool too_far =
      (geometry.HipAnchor(foot) - p_ankle).norm() > geometry.hip_to_knee.norm() + geometry.knee_to_ankle.norm() + 0.02;
  const int seeds = too_far ? 1 : kSeedCount;
  for (int seed = 0; seed < seeds && std::sqrt(cost) > kIkReachableError; ++seed) {
    LegAngles q_seed = guess;
    if (seed > 0) q_seed[0] = hyp_seeds[seed];
    if (seed == kSeedCount - 1) q_seed = {0.0, 0.0, guess[2], guess[3], guess[4], 0.0};
    for (double& v : q_seed) {
      if (!std::isfinite(v)) v = 0.0;
    }
    q_seed = Clamp(q_seed, lo, hi, nullptr);
    Vector6d e_seed;
    const double cost_seed = Refine(geometry, foot, sole_T, lo, hi, &q_seed, &e_seed);
    if (cost_seed < cost) {
      q = q_seed;
      e = e_seed;
      cost = cost_seed;
    }
  }
  result.q = q;
  for (int j = 0; j < 6; ++j) {
    // A joint resting on its limit counts as clamped (the solver was held there).
    if (q[j] <= lo[j] + 1e-12 || q[j] >= hi[j] - 1e-12) result.clamped = true;
  }
  result.reachable = e.head<3>().norm() <= kIkReachableError && e.tail<3>().norm() <= kIkReachableError;
  return result;
}

namespace {

// Accumulates mass-weighted positions.
struct ComSum {
  double m = 0.0;
  Eigen::Vector3d mp = Eigen::Vector3d::Zero();
  void Add(double mass, const Eigen::Vector3d& p) {
    m += mass;
    mp += mass * p;
  }
};

void AddUpperBody(const LegGeometry& g, const JointVector& q, ComSum* s) {
  s->Add(1.2171, Eigen::Vector3d::Zero());  // torso
  // Neck (HeadYaw about z at (0, 0, 0.09)) and head (HeadPitch about y at 0.06 above).
  const Eigen::Vector3d p_neck(0.0, 0.0, 0.09);
  const Eigen::Matrix3d R_neck = AxisRotation(Eigen::Vector3d::UnitZ(), q[Index(Joint::kHeadYaw)]);
  s->Add(0.05, p_neck);
  const Eigen::Vector3d p_head_link = p_neck + R_neck * Eigen::Vector3d(0.0, 0.0, 0.06);
  const Eigen::Matrix3d R_head = R_neck * Ry(q[Index(Joint::kHeadPitch)]);
  s->Add(0.35, p_head_link + R_head * Eigen::Vector3d(0.0, 0.0, 0.005));
  // Arms: ShoulderPitch (y), ShoulderRoll (z), ElbowYaw (x), ElbowRoll (z).
  for (int side = 0; side < 2; ++side) {
    const double sy = side == 0 ? 1.0 : -1.0;
    const int j0 = side == 0 ? Index(Joint::kLShoulderPitch) : Index(Joint::kRShoulderPitch);
    const Eigen::Vector3d p_sh(0.0, sy * 0.098, 0.075);
    const Eigen::Matrix3d R_sh = Ry(q[j0]);
    s->Add(0.07, p_sh);
    const Eigen::Matrix3d R_ua = R_sh * AxisRotation(Eigen::Vector3d::UnitZ(), q[j0 + 1]);
    s->Add(0.15, p_sh + R_ua * Eigen::Vector3d(0.02, sy * 0.01, 0.0));
    const Eigen::Vector3d p_el = p_sh + R_ua * Eigen::Vector3d(g.elbow_x_m, 0.0, 0.009);
    const Eigen::Matrix3d R_el = R_ua * Rx(q[j0 + 2]);
    s->Add(0.035, p_el);
    const Eigen::Matrix3d R_la = R_el * AxisRotation(Eigen::Vector3d::UnitZ(), q[j0 + 3]);
    s->Add(0.2, p_el + R_la * Eigen::Vector3d(0.05, 0.0, 0.0));
  }
}

}  // namespace

Eigen::Vector3d UpperBodyComInTorso(const LegGeometry& geometry, const JointVector& q) {
  ComSum s;
  AddUpperBody(geometry, q, &s);
  return s.mp / s.m;
}

Eigen::Vector3d RobotComInTorso(const LegGeometry& geometry, const JointVector& q) {
  ComSum s;
  AddUpperBody(geometry, q, &s);
  for (Foot foot : {Foot::kLeft, Foot::kRight}) {
    const int j0 = FirstLegJoint(foot);
    LegAngles ql;
    for (int j = 0; j < 6; ++j) ql[j] = q[j0 + j];
    const LegChain c = ComputeChain(geometry, foot, ql);
    s.Add(0.09 + 0.125, c.o[0]);  // hip1 + hip2 at the hip anchor
    s.Add(0.275, c.o[0] + c.R[3] * Mirror(geometry.thigh_com, foot));
    s.Add(0.225, c.knee + c.R[4] * Eigen::Vector3d(0.01, 0.0, -0.045));
    s.Add(0.125, c.ankle);
    const Eigen::Vector3d p_foot = c.roll + c.R[6] * Eigen::Vector3d(0.03, 0.0, -0.035);
    if (geometry.has_toe) {
      s.Add(0.177801, p_foot);
      s.Add(0.022199, p_foot + c.R[6] * Eigen::Vector3d(0.08, 0.0, -0.005));
    } else {
      s.Add(0.2, p_foot);
    }
  }
  return s.mp / s.m;
}

}  // namespace naowalk::walk
