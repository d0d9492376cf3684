#include "sim/scene_from_pose.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace naowalk::sim {

void AppendLinkShapes(const LinkSpec& link, const Eigen::Isometry3d& T_WL, SceneSnapshot* scene) {
  const auto& shapes = link.visuals.empty() ? link.collisions : link.visuals;
  for (const CollisionShape& shape : shapes) {
    const Eigen::Isometry3d T_WS = T_WL * shape.T_LS;
    const Eigen::Quaterniond q_WS(T_WS.linear());
    SceneShape s;
    s.kind = shape.kind;
    s.size = {shape.size.x(), shape.size.y(), shape.size.z()};
    s.p_WS = {T_WS.translation().x(), T_WS.translation().y(), T_WS.translation().z()};
    s.q_WS = {q_WS.w(), q_WS.x(), q_WS.y(), q_WS.z()};
    s.part = link.part;
    s.link_name = link.name;
    scene->shapes.push_back(s);
  }
}

void SetSceneTorso(const Eigen::Isometry3d& T_WT, SceneSnapshot* scene) {
  scene->torso_p_W = {T_WT.translation().x(), T_WT.translation().y(), T_WT.translation().z()};
  const Eigen::Vector3d x_axis = T_WT.linear().col(0);
  scene->torso_yaw_rad = std::atan2(x_axis.y(), x_axis.x());
}

SceneSnapshot SceneFromPose(const RobotModel& model, const Eigen::Isometry3d& T_W_root,
                            const std::vector<double>& joint_angles, double time_s) {
  if (joint_angles.size() != model.actuated_joints.size())
    throw std::invalid_argument("SceneFromPose: " + model.source + ": expected " +
                                std::to_string(model.actuated_joints.size()) + " joint angles, got " +
                                std::to_string(joint_angles.size()));
  for (size_t i = 0; i < joint_angles.size(); ++i)
    if (!std::isfinite(joint_angles[i]))
      throw std::invalid_argument("SceneFromPose: joint " + model.joints[model.actuated_joints[i]].name +
                                  ": expected a finite angle, got " + std::to_string(joint_angles[i]));

  const std::vector<Eigen::Isometry3d> T_RL = model.LinkPosesInRoot(joint_angles);
  SceneSnapshot scene;
  scene.time_s = time_s;
  for (size_t i = 0; i < model.links.size(); ++i) AppendLinkShapes(model.links[i], T_W_root * T_RL[i], &scene);
  SetSceneTorso(T_W_root, &scene);
  return scene;
}

}  // namespace naowalk::sim
