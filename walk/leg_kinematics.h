#pragma once
// Leg geometry, forward and inverse kinematics, and whole-body centre of mass of SimSpark's Nao
// (robot types 0..4), in the ROS torso frame T: origin at the torso box centre, x forward,
// y left, z up; SI units (m, rad, kg). Source: nao_simspark.md §1.2-1.6.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "walk/nao_joints.h"

namespace naowalk::walk {

// A rigid pose: position p (m) and rotation R of a child frame expressed in a parent frame.
struct Pose3 {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
};

// Six leg joint angles (rad, URDF sign): HipYawPitch, HipRoll, HipPitch, KneePitch, AnklePitch,
// AnkleRoll.
using LegAngles = std::array<double, 6>;

// Fixed geometry of one robot type. All offsets are for the LEFT leg at zero pose, in metres;
// the right leg is the mirror image (y negated). Axes of the left leg in T at zero pose:
// HipYawPitch (0, 1/sqrt2, -1/sqrt2) (right: (0, 1/sqrt2, 1/sqrt2)), HipRoll and AnkleRoll
// (1, 0, 0), HipPitch, KneePitch and AnklePitch (0, 1, 0). The arm length is carried too
// because the whole-body COM needs it.
struct LegGeometry {
  int robot_type = 0;
  Eigen::Vector3d p_T_hip{-0.01, 0.055, -0.115};    // HipYawPitch/Roll/Pitch anchor in T
  Eigen::Vector3d hip_to_knee{0.005, 0.0, -0.12};   // knee anchor in the thigh frame
  Eigen::Vector3d knee_to_ankle{0.0, 0.0, -0.10};   // ankle-pitch anchor in the shank frame
  Eigen::Vector3d ankle_to_roll{0.0, 0.0, -0.005};  // ankle-roll anchor in the ankle frame
  Eigen::Vector3d roll_to_sole{0.03, 0.0, -0.045};  // sole point (foot-box bottom centre)
  Eigen::Vector3d thigh_com{0.01, 0.0, -0.04};      // thigh body centre in the thigh frame
  double elbow_x_m = 0.09;                          // shoulder -> elbow anchor along the upper arm (m)
  bool has_toe = false;                             // type 4: foot split into foot + toe (toe joint held at 0)
  // Joint limits of the LEFT leg (rad, URDF sign), in LegAngles order.
  LegAngles q_min{};
  LegAngles q_max{};

  // Geometry of SimSpark robot type 0..4. Throws std::invalid_argument for another type.
  static LegGeometry ForRobotType(int type);

  // Hip anchor of a leg in T (m).
  Eigen::Vector3d HipAnchor(Foot foot) const;
  // Joint limits of a leg (rad); the roll limits of the right leg are the mirrored left ones.
  LegAngles QMin(Foot foot) const;
  LegAngles QMax(Foot foot) const;
  // Torso-centre height above the soles when standing with straight legs (m).
  double StandingHeight() const;
};

// Pose of a foot's sole point (centre of the foot-box bottom face, axes aligned with the foot)
// in T, for leg joint angles q (rad).
Pose3 LegForwardKinematics(const LegGeometry& geometry, Foot foot, const LegAngles& q);

struct LegIkResult {
  LegAngles q{};           // joint angles (rad), always finite and inside the joint limits
  bool reachable = false;  // true when FK(q) matches the target within 1e-9 (m, rad)
  bool clamped = false;    // true when a joint limit was active in the solution
};

// Leg joint angles placing the sole at pose sole_T (in T). Analytic initial guess, then
// damped Gauss-Newton with the 6x6 geometric Jacobian (bounded iterations, no allocation).
// Unreachable or non-finite targets give the nearest reachable solution found, reachable = false.
// Never throws.
LegIkResult LegInverseKinematics(const LegGeometry& geometry, Foot foot, const Pose3& sole_T);

// Total mass of the SimSpark Nao (kg), identical for every robot type.
constexpr double kNaoTotalMassKg = 4.6071;
// Mass of the upper body (torso, neck, head, both arms) and of the two legs (kg).
constexpr double kNaoUpperBodyMassKg = 2.5271;
constexpr double kNaoLegsMassKg = 2.08;

// Whole-robot centre of mass in T (m) for all 22 joint angles q (rad).
Eigen::Vector3d RobotComInTorso(const LegGeometry& geometry, const JointVector& q);
// Centre of mass of the upper body (torso, neck, head, arms) in T (m).
Eigen::Vector3d UpperBodyComInTorso(const LegGeometry& geometry, const JointVector& q);

// Rotation of angle (rad) about a unit axis.
Eigen::Matrix3d AxisRotation(const Eigen::Vector3d& axis, double angle);

}  // namespace naowalk::walk
