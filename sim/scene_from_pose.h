// The scene snapshot of a robot placed by its root pose and joint angles, without a simulator:
// forward kinematics through the RobotModel. It rebuilds, from a log, exactly what
// World::Snapshot() hands out for the same pose (same shapes, order, parts and link names).
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "sim/robot_model.h"
#include "sim/scene.h"

namespace naowalk::sim {

// The two steps World::Snapshot() and SceneFromPose() share, so their scenes cannot drift
// apart: one SceneShape per visual of `link` (per collision if it has no visual) at link pose
// T_WL, appended in order; and the torso position and heading from the torso pose T_WT.
void AppendLinkShapes(const LinkSpec& link, const Eigen::Isometry3d& T_WL, SceneSnapshot* scene);
void SetSceneTorso(const Eigen::Isometry3d& T_WT, SceneSnapshot* scene);

// The snapshot of `model` with its root link (links[0], the torso in every naowalk model) at
// `T_W_root` in the world frame W (metres) and its actuated joints at `joint_angles` (rad,
// model order, size == model.actuated_joints.size()). Per link, in link order, one SceneShape
// per visual (or per collision if the link has no visual), exactly as World::Snapshot():
// p_WS/q_WS the shape frame T_W_root * T_RL * T_LS. torso_p_W is the root link origin,
// torso_yaw_rad the heading of its x axis, time_s is copied, the overlay is left empty.
// Throws std::invalid_argument if joint_angles has the wrong size or a value is not finite.
SceneSnapshot SceneFromPose(const RobotModel& model, const Eigen::Isometry3d& T_W_root,
                            const std::vector<double>& joint_angles, double time_s);

}  // namespace naowalk::sim
