#include "tools/server/world_perception.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace naowalk::server {
namespace {

// As sim::World and the agent: a value in degrees is radians times this.
constexpr double kRadToDeg = 180.0 / M_PI;

// naowalk (x forward, y left, z up) -> SimSpark's body frame (x right, y forward, z up).
protocol::Vec3 ToSimSpark(const Eigen::Vector3d& v, double scale = 1.0) {
  return {-v.y() * scale, v.x() * scale, v.z() * scale};
}

}  // namespace

WorldPerception::WorldPerception(const sim::RobotModel& model, int robot_type, const sim::SensorConfig& sensors) {
  joints_ = protocol::JointsOfType(robot_type, &joint_count_);
  for (int t = 0; t < joint_count_; ++t) {
    const int a = model.FindActuated(std::string(joints_[t].urdf));
    if (a < 0)
      throw std::invalid_argument(model.source + ": expected the joint " + std::string(joints_[t].urdf) + " (" +
                                  std::string(joints_[t].perceptor) + ") of robot type " + std::to_string(robot_type) +
                                  ", found none");
    actuated_[static_cast<size_t>(t)] = a;
  }
  for (int side = 0; side < 2; ++side) {
    foot_centre_[static_cast<size_t>(side)] =
        model.LinkCentre(sensors.foot_links[static_cast<size_t>(side)], "foot link");
  }
  head_link_ = model.FindLink("head");
  if (head_link_ >= 0) head_centre_ = model.links[static_cast<size_t>(head_link_)].p_LC;
}

void WorldPerception::Fill(const sim::SensorReadings& s, protocol::PerceptionText* out) const {
  out->gyr_degps = ToSimSpark(s.gyro_T, kRadToDeg);
  out->acc_mps2 = ToSimSpark(s.accel_T);
  for (int t = 0; t < joint_count_; ++t)
    out->hinge_deg[static_cast<size_t>(t)] =
        joints_[t].sign * s.joint_angle_rad[static_cast<size_t>(actuated_[static_cast<size_t>(t)])] * kRadToDeg;
  for (int side = 0; side < 2; ++side) {
    const sim::FootSensor& f = s.feet[static_cast<size_t>(side)];
    protocol::FrpText& frp = out->frp[static_cast<size_t>(side)];
    frp.present = f.in_contact;
    if (!f.in_contact) continue;
    frp.c_m = ToSimSpark(f.cop_F - foot_centre_[static_cast<size_t>(side)]);
    frp.f_n = ToSimSpark(f.force_F);
  }
  out->frp[2].present = out->frp[3].present = false;
}

Eigen::Vector3d WorldPerception::HeadPosition(const sim::World& world) const {
  if (head_link_ < 0) return world.ground_truth().T_WT.translation();
  return world.link_pose(head_link_) * head_centre_;
}

Eigen::Isometry3d WorldPerception::CameraPose(const sim::World& world) const {
  if (head_link_ < 0) return world.ground_truth().T_WT;
  Eigen::Isometry3d T = world.link_pose(head_link_);
  T.translation() = T * head_centre_;
  return T;
}

}  // namespace naowalk::server
