#include "sim/beam.h"

#include <algorithm>
#include <cmath>

namespace naowalk::sim {

double LowestCollisionPointZ(const RobotModel& model, const Eigen::Isometry3d& T_W_root,
                             const std::vector<Eigen::Isometry3d>& T_root_L) {
  double lowest = 0.0;
  bool any = false;
  for (size_t i = 0; i < model.links.size(); ++i) {
    for (const CollisionShape& shape : model.links[i].collisions) {
      const Eigen::Isometry3d T = T_W_root * T_root_L[i] * shape.T_LS;
      double extent = 0.0;                                       // lowest point below the shape centre along world z
      const Eigen::Vector3d up = T.linear().transpose().col(2);  // world z in shape axes
      switch (shape.kind) {
        case ShapeKind::kBox:
          extent = 0.5 * (std::abs(up.x()) * shape.size.x() + std::abs(up.y()) * shape.size.y() +
                          std::abs(up.z()) * shape.size.z());
          break;
        case ShapeKind::kSphere: extent = shape.size.x(); break;
        case ShapeKind::kCapsule: extent = shape.size.x() + 0.5 * shape.size.y() * std::abs(up.z()); break;
        case ShapeKind::kCylinder:
          extent = 0.5 * shape.size.y() * std::abs(up.z()) +
                   shape.size.x() * std::sqrt(std::max(0.0, 1.0 - up.z() * up.z()));
          break;
      }
      const double bottom = T.translation().z() - extent;
      lowest = any ? std::min(lowest, bottom) : bottom;
      any = true;
    }
  }
  return lowest;
}

std::vector<Eigen::Isometry3d> BeamLinkPoses(const RobotModel& model, const BeamPose& pose) {
  std::vector<double> q = pose.joint_angle_rad;
  q.resize(model.actuated_joints.size(), 0.0);
  const auto T_root_L = model.LinkPosesInRoot(q);
  Eigen::Isometry3d T_W_root = Eigen::Isometry3d::Identity();
  T_W_root.rotate(Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()));
  double z = pose.torso_z_m;
  if (z < 0) z = pose.clearance_m - LowestCollisionPointZ(model, T_W_root, T_root_L);
  T_W_root.pretranslate(Eigen::Vector3d(pose.x_m, pose.y_m, z));
  std::vector<Eigen::Isometry3d> T_WL(model.links.size());
  for (size_t i = 0; i < model.links.size(); ++i) T_WL[i] = T_W_root * T_root_L[i];
  return T_WL;
}

}  // namespace naowalk::sim
