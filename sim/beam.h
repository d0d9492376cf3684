// Where a beam puts the robot: the link poses of a BeamPose, a pure function of the model.
// sim::World::Beam() places its bodies there; no ODE here.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "sim/robot_model.h"

namespace naowalk::sim {

// Where Beam() puts the robot: torso at (x, y) with heading yaw, the given joint angles, zero
// velocity. With torso_z < 0 the robot is lowered until its lowest collision shape sits
// `clearance_m` above the ground.
struct BeamPose {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
  std::vector<double> joint_angle_rad;  // per actuated joint; empty = all zero
  double torso_z_m = -1.0;
  double clearance_m = 0.0005;
  // World::Beam: keep the hinge motors' velocities and the joint commands received and in
  // flight, as a server's beam or trainer move does (it moves the bodies, not the motors);
  // false (naowalk's own beam): every command is zero after the beam.
  bool keep_joint_commands = false;
};

// Lowest point of the model's collision shapes along world z (m) when its root link frame is
// at T_W_root and its links at T_root_L (from RobotModel::LinkPosesInRoot); 0 without shapes.
double LowestCollisionPointZ(const RobotModel& model, const Eigen::Isometry3d& T_W_root,
                             const std::vector<Eigen::Isometry3d>& T_root_L);

// Every link frame in the world (T_WL, one per link, model order) for the pose. Joint angles
// missing from pose.joint_angle_rad are 0, extra ones are ignored.
std::vector<Eigen::Isometry3d> BeamLinkPoses(const RobotModel& model, const BeamPose& pose);

}  // namespace naowalk::sim
