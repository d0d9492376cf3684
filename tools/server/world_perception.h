// naowalk's world seen through rcssserver3d's perceptors: sim::World's sensor readings (already
// on SimSpark's 2-decimal grid, tools/agent/perception.h's frames and signs) turned back into the
// server's units and frames (protocol::PerceptionText), and the hinge effectors' table order
// mapped onto the model's actuated joints. The inverse of the agent's SensorConversion: a value
// written here and read by the agent is the world's value bit for bit.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string_view>
#include <vector>

#include "sim/robot_model.h"
#include "sim/world.h"
#include "tools/protocol/perception_text.h"
#include "tools/server/vision_noise.h"

namespace naowalk::server {

class WorldPerception {
 public:
  // Throws std::invalid_argument naming the joint when the model lacks one of the type's joints
  // or a foot link of `sensors`.
  WorldPerception(const sim::RobotModel& model, int robot_type, const sim::SensorConfig& sensors = {});

  // The perceptors of one cycle (no allocation): GYR, ACC, HJ and FRP from `s`; time and GS are
  // the caller's. A foot's FRP is the whole foot's reading (a toe's contacts included: naowalk's
  // world reads a foot with its toe as one sensor, so type 4's lf1/rf1 are never sent).
  void Fill(const sim::SensorReadings& s, protocol::PerceptionText* out) const;

  // The table index (protocol::JointsOfType order) -> the model's actuated index.
  int actuated(int table_index) const { return actuated_[static_cast<size_t>(table_index)]; }
  int joint_count() const { return joint_count_; }
  // The head body's centre in the world, where the head camera's mypos is measured (m).
  Eigen::Vector3d HeadPosition(const sim::World& world) const;
  // The head camera: at the head body's centre, facing along the head link's +x.
  Eigen::Isometry3d CameraPose(const sim::World& world) const;
  // Adds to `see` the robot's own body parts the camera at T_WC sees (P, team `team`, id `unum`):
  // the centres of head, rlowerarm, llowerarm, rfoot and lfoot, as rcssserver3d's
  // RestrictedVisionPerceptor, which does not leave its own robot out: each within 60 degrees
  // of the camera's axis horizontally and vertically and farther than 0.1 m (so never its own
  // head). No allocation; `team` must outlive the message.
  // `noise` as tools/server/field_vision.h's.
  void SeeOwnBody(const sim::World& world, const Eigen::Isometry3d& T_WC, std::string_view team, int unum,
                  protocol::SeeText* see, VisionNoise* noise = nullptr) const;

 private:
  const protocol::JointName* joints_ = nullptr;
  int joint_count_ = 0;
  std::array<int, protocol::kMaxJoints> actuated_{};
  std::array<Eigen::Vector3d, 2> foot_centre_;
  struct BodyPart {
    const char* name;  // the server's ObjectState id
    int link = -1;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  };
  std::array<BodyPart, protocol::SeenPlayer::kMaxParts> body_parts_{};
  int head_link_ = -1;
  Eigen::Vector3d head_centre_ = Eigen::Vector3d::Zero();
};

}  // namespace naowalk::server
