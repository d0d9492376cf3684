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
  const char* const parts[] = {"head", "rlowerarm", "llowerarm", "rfoot", "lfoot"};
  for (size_t k = 0; k < body_parts_.size(); ++k) {
    body_parts_[k].name = parts[k];
    body_parts_[k].link = model.FindLink(parts[k]);
    if (body_parts_[k].link >= 0) body_parts_[k].centre = model.links[static_cast<size_t>(body_parts_[k].link)].p_LC;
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

void WorldPerception::SeeOwnBody(const sim::World& world, const Eigen::Isometry3d& T_WC, std::string_view team,
                                 int unum, protocol::SeeText* see, VisionNoise* noise) const {
  constexpr double kHalfViewDeg = 60.0, kNearestM = 0.1;
  if (see->player_count == protocol::SeeText::kMaxPlayers) return;
  protocol::SeenPlayer& player = see->players[static_cast<size_t>(see->player_count)];
  player.team = team;
  player.id = unum;
  player.part_count = 0;
  const Eigen::Isometry3d T_CW = T_WC.inverse();
  for (const BodyPart& part : body_parts_) {
    if (part.link < 0) continue;
    // The server drops what lies within 0.1 m before the calibration offset, then tests the cone.
    const Eigen::Vector3d p_true_C = T_CW * (world.link_pose(part.link) * part.centre);
    if (p_true_C.norm() <= kNearestM) continue;
    const Eigen::Vector3d p_C = p_true_C + (noise ? noise->calibration() : Eigen::Vector3d::Zero());
    protocol::Polar q;
    q.distance_m = p_C.norm();
    q.horizontal_deg = std::atan2(p_C.y(), p_C.x()) * kRadToDeg;
    q.vertical_deg = std::atan2(p_C.z(), std::hypot(p_C.x(), p_C.y())) * kRadToDeg;
    if (std::abs(q.horizontal_deg) > kHalfViewDeg || std::abs(q.vertical_deg) > kHalfViewDeg) continue;
    if (noise) noise->Perturb(&q);
    player.parts[static_cast<size_t>(player.part_count++)] = {part.name, q};
  }
  if (player.part_count > 0) ++see->player_count;
}

Eigen::Isometry3d WorldPerception::CameraPose(const sim::World& world) const {
  if (head_link_ < 0) return world.ground_truth().T_WT;
  Eigen::Isometry3d T = world.link_pose(head_link_);
  T.translation() = T * head_centre_;
  return T;
}

}  // namespace naowalk::server
