// The immutable description of a robot, loaded from a URDF. One RobotModel is shared by
// every world that simulates it (an optimiser builds it once, then many worlds).
// urdfdom stays inside robot_model.cc: this header holds plain value types only.
#pragma once

#include <Eigen/Geometry>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/scene.h"

namespace naowalk::sim {

// Thrown for every problem with a model file: the message names the file, the element,
// what was expected and what was found.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CollisionShape {
  ShapeKind kind = ShapeKind::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();          // same layout as SceneShape::size
  Eigen::Isometry3d T_LS = Eigen::Isometry3d::Identity();  // shape frame in link frame
};

struct LinkSpec {
  std::string name;
  double mass_kg = 0.0;
  Eigen::Vector3d p_LC = Eigen::Vector3d::Zero();  // centre of mass in the link frame
  Eigen::Matrix3d I_C = Eigen::Matrix3d::Zero();   // inertia about the COM, link-frame axes
  std::vector<CollisionShape> collisions;
  std::vector<CollisionShape> visuals;  // drawn only; empty falls back to collisions
  BodyPart part = BodyPart::kOther;
  int parent_joint = -1;  // -1 for the root link
};

enum class JointType { kRevolute, kContinuous, kFixed };

struct JointSpec {
  std::string name;
  JointType type = JointType::kRevolute;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d T_PJ = Eigen::Isometry3d::Identity();  // joint frame in the parent link frame
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();       // unit axis in the joint frame
  double lower_rad = 0.0, upper_rad = 0.0;                 // revolute only
  double velocity_limit_radps = 0.0;
  double effort_limit_nm = 0.0;
};

struct RobotModel {
  std::string name;
  std::string source;                // file it came from, for messages
  std::vector<LinkSpec> links;       // links[0] is the root
  std::vector<JointSpec> joints;     // in tree order: a parent link precedes its children
  std::vector<int> actuated_joints;  // indices into joints of the revolute/continuous ones
  double total_mass_kg = 0.0;

  // Index of the named link or joint, or -1.
  int FindLink(const std::string& name) const;
  // The named link's centre of mass in its frame (where SimSpark's body sits); throws
  // std::invalid_argument "<source>: expected <what> <name>, found none" without that link.
  Eigen::Vector3d LinkCentre(const std::string& name, const std::string& what) const;
  int FindJoint(const std::string& name) const;
  // Index into actuated_joints of the named joint, or -1.
  int FindActuated(const std::string& name) const;

  // Link frames relative to the root link frame for the given actuated joint angles
  // (size == actuated_joints.size()).
  std::vector<Eigen::Isometry3d> LinkPosesInRoot(const std::vector<double>& q) const;
  // Whole-body centre of mass in the root link frame at the given joint angles.
  Eigen::Vector3d ComInRoot(const std::vector<double>& q) const;
};

// Loads a URDF file. Throws ModelError for a missing or unreadable file, malformed XML, a link
// without <inertial>, a non-positive mass or inertia, a mesh geometry, or a joint type other
// than revolute, continuous and fixed. A <collision name="capsule"> with a cylinder geometry
// becomes a capsule of that radius and cylinder length (urdfdom 3 has no capsule element).
RobotModel LoadRobotModel(const std::string& urdf_path);

// The same from a string; `source_name` is used in error messages.
RobotModel ParseRobotModel(const std::string& urdf_xml, const std::string& source_name);

}  // namespace naowalk::sim
