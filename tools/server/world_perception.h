// naowalk's world seen through rcssserver3d's perceptors: sim::World's sensor readings (already
// on SimSpark's 2-decimal grid, tools/agent/perception.h's frames and signs) turned back into the
// server's units and frames (protocol::PerceptionText), and the hinge effectors' table order
// mapped onto the model's actuated joints. The inverse of the agent's SensorConversion: a value
// written here and read by the agent is the world's value bit for bit.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "sim/robot_model.h"
#include "sim/world.h"
#include "tools/protocol/perception_text.h"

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

 private:
  const protocol::JointName* joints_ = nullptr;
  int joint_count_ = 0;
  std::array<int, protocol::kMaxJoints> actuated_{};
  std::array<Eigen::Vector3d, 2> foot_centre_;
  int head_link_ = -1;
  Eigen::Vector3d head_centre_ = Eigen::Vector3d::Zero();
};

}  // namespace naowalk::server
