#include "sim/robot_model.h"

#include <console_bridge/console.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>

#include "sim/input_file.h"

namespace naowalk::sim {
namespace {

// urdfdom reports parse problems through console_bridge; keep the last error so the
// exception can say what the parser saw.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN && last_error.empty()) last_error = text;
  }
  std::string last_error;
};

std::mutex& ParserMutex() {
  static std::mutex m;
  return m;
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  T.linear() = q.normalized().toRotationMatrix();
  return T;
}

BodyPart GuessBodyPart(const std::string& link) {
  auto has = [&](const char* s) { return link.find(s) != std::string::npos; };
  if (has("torso") || link == "body" || link == "base_link") return BodyPart::kTorso;
  if (has("head") || has("neck")) return BodyPart::kHead;
  if (has("foot") || has("toe") || has("sole")) return BodyPart::kFoot;
  if (has("arm") || has("shoulder") || has("elbow") || has("hand")) return BodyPart::kArm;
  if (has("hip") || has("thigh") || has("shank") || has("ankle") || has("leg")) return BodyPart::kLeg;
  return BodyPart::kOther;
}

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

CollisionShape ConvertGeometry(const urdf::Geometry& geometry, const urdf::Pose& origin, bool named_capsule,
                               const std::string& where) {
  CollisionShape shape;
  shape.T_LS = ToIsometry(origin);
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(geometry);
      shape.kind = ShapeKind::kBox;
      shape.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sphere = static_cast<const urdf::Sphere&>(geometry);
      shape.kind = ShapeKind::kSphere;
      shape.size = Eigen::Vector3d(sphere.radius, 0, 0);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
      shape.kind = named_capsule ? ShapeKind::kCapsule : ShapeKind::kCylinder;
      shape.size = Eigen::Vector3d(cylinder.radius, cylinder.length, 0);
      break;
    }
    case urdf::Geometry::MESH:
      throw ModelError(where + ": expected a box, sphere, cylinder or capsule geometry, got a mesh");
  }
  if (!Finite(shape.size) || (shape.size.array() < 0).any() || shape.size[0] <= 0)
    throw ModelError(where + ": expected positive finite geometry sizes");
  if (!shape.T_LS.matrix().allFinite()) throw ModelError(where + ": origin is not finite");
  return shape;
}

void AddJointRecursively(const urdf::ModelInterface& urdf, const urdf::Link& link, int link_index, RobotModel& model,
                         const std::string& file);

int AddLink(const urdf::Link& link, int parent_joint, RobotModel& model, const std::string& file) {
  const std::string where = file + ": link '" + link.name + "'";
  LinkSpec spec;
  spec.name = link.name;
  spec.parent_joint = parent_joint;
  spec.part = GuessBodyPart(link.name);
  if (!link.inertial) throw ModelError(where + ": expected an <inertial> element (ODE bodies need mass), got none");
  const urdf::Inertial& inertial = *link.inertial;
  if (!(inertial.mass > 0.0) || !std::isfinite(inertial.mass))
    throw ModelError(where + ": <mass value>: expected a positive finite mass in kg, got " +
                     std::to_string(inertial.mass));
  const Eigen::Isometry3d T_LI = ToIsometry(inertial.origin);
  Eigen::Matrix3d I_I;
  I_I << inertial.ixx, inertial.ixy, inertial.ixz, inertial.ixy, inertial.iyy, inertial.iyz, inertial.ixz, inertial.iyz,
      inertial.izz;
  if (!I_I.allFinite()) throw ModelError(where + ": <inertia>: expected finite values");
  spec.mass_kg = inertial.mass;
  spec.p_LC = T_LI.translation();
  spec.I_C = T_LI.linear() * I_I * T_LI.linear().transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(spec.I_C);
  if (eig.eigenvalues().minCoeff() <= 0.0)
    throw ModelError(where +
                     ": <inertia>: expected a positive definite inertia matrix, got "
                     "smallest principal moment " +
                     std::to_string(eig.eigenvalues().minCoeff()));
  for (size_t i = 0; i < link.collision_array.size(); ++i) {
    const auto& c = link.collision_array[i];
    if (!c || !c->geometry) continue;
    spec.collisions.push_back(
        ConvertGeometry(*c->geometry, c->origin, c->name == "capsule", where + " collision " + std::to_string(i)));
  }
  for (size_t i = 0; i < link.visual_array.size(); ++i) {
    const auto& v = link.visual_array[i];
    if (!v || !v->geometry) continue;
    spec.visuals.push_back(
        ConvertGeometry(*v->geometry, v->origin, v->name == "capsule", where + " visual " + std::to_string(i)));
  }
  model.links.push_back(std::move(spec));
  return static_cast<int>(model.links.size()) - 1;
}

void AddJointRecursively(const urdf::ModelInterface& urdf, const urdf::Link& link, int link_index, RobotModel& model,
                         const std::string& file) {
  for (const auto& joint : link.child_joints) {
    const std::string where = file + ": joint '" + joint->name + "'";
    JointSpec spec;
    spec.name = joint->name;
    spec.parent_link = link_index;
    spec.T_PJ = ToIsometry(joint->parent_to_joint_origin_transform);
    if (!spec.T_PJ.matrix().allFinite()) throw ModelError(where + ": origin is not finite");
    switch (joint->type) {
      case urdf::Joint::REVOLUTE: spec.type = JointType::kRevolute; break;
      case urdf::Joint::CONTINUOUS: spec.type = JointType::kContinuous; break;
      case urdf::Joint::FIXED: spec.type = JointType::kFixed; break;
      default: {
        static const char* names[] = {"unknown", "revolute", "continuous", "prismatic", "floating", "planar", "fixed"};
        const int t = static_cast<int>(joint->type);
        throw ModelError(where + ": type: expected revolute, continuous or fixed, got " +
                         std::string(t >= 0 && t < 7 ? names[t] : "unknown"));
      }
    }
    if (spec.type != JointType::kFixed) {
      Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
      if (!Finite(axis) || axis.norm() < 1e-9) throw ModelError(where + ": axis: expected a non-zero finite vector");
      spec.axis_J = axis.normalized();
      if (spec.type == JointType::kRevolute) {
        if (!joint->limits) throw ModelError(where + ": expected a <limit> element for a revolute joint, got none");
        spec.lower_rad = joint->limits->lower;
        spec.upper_rad = joint->limits->upper;
        if (!(spec.lower_rad <= spec.upper_rad))
          throw ModelError(where + ": limit: expected lower <= upper, got " + std::to_string(spec.lower_rad) + " > " +
                           std::to_string(spec.upper_rad));
      }
      if (joint->limits) {
        spec.velocity_limit_radps = joint->limits->velocity;
        spec.effort_limit_nm = joint->limits->effort;
      }
      if (!(spec.velocity_limit_radps > 0) || !(spec.effort_limit_nm > 0))
        throw ModelError(where + ": limit: expected positive velocity and effort, got velocity " +
                         std::to_string(spec.velocity_limit_radps) + ", effort " +
                         std::to_string(spec.effort_limit_nm));
    }
    const auto child = urdf.getLink(joint->child_link_name);
    if (!child) throw ModelError(where + ": child link '" + joint->child_link_name + "' not found");
    const int joint_index = static_cast<int>(model.joints.size());
    model.joints.push_back(spec);
    const int child_index = AddLink(*child, joint_index, model, file);
    model.joints[joint_index].child_link = child_index;
    if (spec.type != JointType::kFixed) model.actuated_joints.push_back(joint_index);
    AddJointRecursively(urdf, *child, child_index, model, file);
  }
}

Eigen::Isometry3d JointMotion(const JointSpec& joint, double q) {
  Eigen::Isometry3d T = joint.T_PJ;
  if (joint.type != JointType::kFixed) T.rotate(Eigen::AngleAxisd(q, joint.axis_J));
  return T;
}

}  // namespace

int RobotModel::FindLink(const std::string& n) const {
  for (size_t i = 0; i < links.size(); ++i)
    if (links[i].name == n) return static_cast<int>(i);
  return -1;
}

Eigen::Vector3d RobotModel::LinkCentre(const std::string& name, const std::string& what) const {
  const int link = FindLink(name);
  if (link < 0) throw std::invalid_argument(source + ": expected " + what + " " + name + ", found none");
  return links[static_cast<size_t>(link)].p_LC;
}

int RobotModel::FindJoint(const std::string& n) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == n) return static_cast<int>(i);
  return -1;
}

int RobotModel::FindActuated(const std::string& n) const {
  for (size_t i = 0; i < actuated_joints.size(); ++i)
    if (joints[actuated_joints[i]].name == n) return static_cast<int>(i);
  return -1;
}

std::vector<Eigen::Isometry3d> RobotModel::LinkPosesInRoot(const std::vector<double>& q) const {
  std::vector<Eigen::Isometry3d> T(links.size(), Eigen::Isometry3d::Identity());
  std::vector<double> joint_q(joints.size(), 0.0);
  for (size_t i = 0; i < actuated_joints.size() && i < q.size(); ++i) joint_q[actuated_joints[i]] = q[i];
  for (size_t j = 0; j < joints.size(); ++j)
    T[joints[j].child_link] = T[joints[j].parent_link] * JointMotion(joints[j], joint_q[j]);
  return T;
}

Eigen::Vector3d RobotModel::ComInRoot(const std::vector<double>& q) const {
  const auto T = LinkPosesInRoot(q);
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < links.size(); ++i) weighted += links[i].mass_kg * (T[i] * links[i].p_LC);
  return weighted / total_mass_kg;
}

RobotModel ParseRobotModel(const std::string& urdf_xml, const std::string& source_name) {
  urdf::ModelInterfaceSharedPtr urdf;
  std::string parser_error;
  {
    std::lock_guard<std::mutex> lock(ParserMutex());
    CapturingOutputHandler handler;
    console_bridge::useOutputHandler(&handler);
    urdf = urdf::parseURDF(urdf_xml);
    console_bridge::restorePreviousOutputHandler();
    parser_error = handler.last_error;
  }
  if (!urdf)
    throw ModelError(source_name + ": expected a valid URDF robot, got a parse error: " +
                     (parser_error.empty() ? std::string("malformed XML") : parser_error));
  const auto root = urdf->getRoot();
  if (!root) throw ModelError(source_name + ": expected a root link, got none");
  RobotModel model;
  model.name = urdf->getName();
  model.source = source_name;
  AddLink(*root, -1, model, source_name);
  AddJointRecursively(*urdf, *root, 0, model, source_name);
  for (const auto& link : model.links) model.total_mass_kg += link.mass_kg;
  return model;
}

RobotModel LoadRobotModel(const std::string& urdf_path) {
  std::string reason;
  const std::optional<std::string> text = ReadInputFile(urdf_path, reason);
  if (!text) throw ModelError(urdf_path + ": expected a readable URDF file, got " + reason);
  return ParseRobotModel(*text, urdf_path);
}

}  // namespace naowalk::sim
