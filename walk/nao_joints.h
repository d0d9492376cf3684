#pragma once
// Joint indices, names and angle vector of the simulated Nao (22 hinges of SimSpark's Nao).

#include <array>

namespace naowalk::walk {

// Joint order of every JointVector. Angles use the URDF / real-Nao sign convention (radians,
// right-hand rotation of the child about the axis listed in walk/leg_kinematics.h), not
// SimSpark's raw hinge signs (see nao_simspark.md §1.10 for the mapping).
enum class Joint : int {
  kHeadYaw,
  kHeadPitch,
  kLShoulderPitch,
  kLShoulderRoll,
  kLElbowYaw,
  kLElbowRoll,
  kRShoulderPitch,
  kRShoulderRoll,
  kRElbowYaw,
  kRElbowRoll,
  kLHipYawPitch,
  kLHipRoll,
  kLHipPitch,
  kLKneePitch,
  kLAnklePitch,
  kLAnkleRoll,
  kRHipYawPitch,
  kRHipRoll,
  kRHipPitch,
  kRKneePitch,
  kRAnklePitch,
  kRAnkleRoll,
};

constexpr int kJointCount = 22;

// Real-Nao joint names, indexed by Joint.
constexpr std::array<const char*, kJointCount> kJointNames = {
    "HeadYaw",        "HeadPitch",     "LShoulderPitch", "LShoulderRoll", "LElbowYaw",    "LElbowRoll",
    "RShoulderPitch", "RShoulderRoll", "RElbowYaw",      "RElbowRoll",    "LHipYawPitch", "LHipRoll",
    "LHipPitch",      "LKneePitch",    "LAnklePitch",    "LAnkleRoll",    "RHipYawPitch", "RHipRoll",
    "RHipPitch",      "RKneePitch",    "RAnklePitch",    "RAnkleRoll",
};

// Joint angles in radians, indexed by Joint.
using JointVector = std::array<double, kJointCount>;

enum class Foot { kLeft, kRight };

constexpr int Index(Joint j) { return static_cast<int>(j); }
constexpr Foot Other(Foot f) { return f == Foot::kLeft ? Foot::kRight : Foot::kLeft; }
// First leg joint (HipYawPitch) of a foot's chain; the six leg joints are contiguous.
constexpr int FirstLegJoint(Foot f) {
  return f == Foot::kLeft ? Index(Joint::kLHipYawPitch) : Index(Joint::kRHipYawPitch);
}

}  // namespace naowalk::walk
