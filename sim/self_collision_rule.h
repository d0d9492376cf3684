// rcssserver3d's self-collision rule for one robot (SoccerRuleAspect::AnalyseSelfCollisionFouls
// and UpdateSelfCollisions, BoxCollider::CheckCollisions; sim/world_config.h's
// SelfCollisionRuleConfig says what it does). Pure geometry and counting: World owns one, feeds
// it the links' poses after every step and zeroes the motors of the joints it reports frozen.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "sim/robot_model.h"
#include "sim/world_config.h"

namespace naowalk::sim {

class SelfCollisionRule {
 public:
  // Finds the model's box colliders of the rule's links (those it lacks are left out) and the
  // joints of each limb. step_s converts the rule's times into steps.
  SelfCollisionRule(const RobotModel& model, const SelfCollisionRuleConfig& config, double step_s);

  // The links whose world poses Update() reads (model link indices, no repeats).
  const std::vector<int>& links() const { return links_; }
  // One step of the game: frozen joints whose time is up thaw, then every colliding pair freezes
  // the joints of both its limbs that may be frozen again. T_WL holds a pose for each of links(),
  // in that order. Returns the number of colliding pairs. No allocation.
  int Update(const std::vector<Eigen::Isometry3d>& T_WL);
  // The game is paused (the server's BeforeKickOff): everything thaws and may freeze again.
  void Reset();

  bool frozen(size_t actuated_joint) const { return frozen_[actuated_joint]; }
  // The last colliding pair of Update() (link names), for a log line.
  const std::string& last_pair_a() const { return last_a_; }
  const std::string& last_pair_b() const { return last_b_; }

  // The counting state, for World::SaveState: the step count and, per actuated joint, the step
  // it was last frozen at (< 0: never, or free again).
  struct State {
    long step = 0;
    std::vector<long> frozen_at;
  };
  State state() const;
  void set_state(const State& s);

 private:
  struct Box {
    int link_slot = 0;  // index into links()
    Eigen::Isometry3d T_LS = Eigen::Isometry3d::Identity();
    Eigen::Vector3d half = Eigen::Vector3d::Zero();
    int limb = -1;        // -1: the torso (freezes nothing)
    int parent_box = -1;  // the box of the link above it that it never collides with
    std::string name;
  };
  bool Collide(const Box& a, const Eigen::Isometry3d& A, const Box& b, const Eigen::Isometry3d& B) const;
  void Freeze(int limb);

  double tolerance_m_;
  long frozen_steps_, refreeze_steps_;
  std::vector<int> links_;
  std::vector<Box> boxes_;
  std::vector<Eigen::Isometry3d> box_poses_;
  std::array<std::vector<size_t>, 4> limb_joints_;  // left arm, right arm, left leg, right leg
  std::vector<bool> frozen_;
  std::vector<long> frozen_at_;
  long step_ = 0;
  std::string last_a_, last_b_;
};

}  // namespace naowalk::sim
