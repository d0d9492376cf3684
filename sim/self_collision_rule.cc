#include "sim/self_collision_rule.h"

#include <algorithm>
#include <cmath>

namespace naowalk::sim {
namespace {

// The rule's colliders (nao_hetero.rsg, naoarm.rsg, naoleg.rsg, naolegtoe.rsg): the link, its
// limb (-1 the torso; 0 left arm, 1 right arm, 2 left leg, 3 right leg) and the link above it
// that the server never checks it against (addNotCollideWithColliderName), if any.
struct RuleLink {
  const char* name;
  int limb;
  const char* not_with;
};
constexpr RuleLink kRuleLinks[] = {
    {"torso", -1, nullptr},    {"lupperarm", 0, nullptr}, {"llowerarm", 0, nullptr}, {"rupperarm", 1, nullptr},
    {"rlowerarm", 1, nullptr}, {"lthigh", 2, "torso"},    {"lshank", 2, "lthigh"},   {"lfoot", 2, "lshank"},
    {"ltoe", 2, "lfoot"},      {"rthigh", 3, "torso"},    {"rshank", 3, "rthigh"},   {"rfoot", 3, "rshank"},
    {"rtoe", 3, "rfoot"},
};
// The joints each limb's colliders freeze (addSCFreezeJointEffName: an arm's 4, a leg's 6 or 7).
constexpr const char* kLimbJoints[4][7] = {
    {"LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", nullptr, nullptr, nullptr},
    {"RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", nullptr, nullptr, nullptr},
    {"LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll", "LToePitch"},
    {"RHipYawPitch", "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll", "RToePitch"},
};

}  // namespace

SelfCollisionRule::SelfCollisionRule(const RobotModel& model, const SelfCollisionRuleConfig& config, double step_s)
    : tolerance_m_(config.tolerance_m),
      frozen_steps_(std::lround(config.frozen_s / step_s)),
      refreeze_steps_(std::lround((config.frozen_s + config.thaw_s) / step_s)) {
  std::vector<int> box_of_link(model.links.size(), -1);
  for (const RuleLink& r : kRuleLinks) {
    const int link = model.FindLink(r.name);
    if (link < 0) continue;
    const LinkSpec& spec = model.links[static_cast<size_t>(link)];
    for (const CollisionShape& shape : spec.collisions) {
      if (shape.kind != ShapeKind::kBox) continue;
      Box b;
      b.link_slot = static_cast<int>(links_.size());
      b.T_LS = shape.T_LS;
      b.half = 0.5 * shape.size;
      b.limb = r.limb;
      b.name = r.name;
      if (r.not_with) {
        const int above = model.FindLink(r.not_with);
        b.parent_box = above >= 0 ? box_of_link[static_cast<size_t>(above)] : -1;
      }
      box_of_link[static_cast<size_t>(link)] = static_cast<int>(boxes_.size());
      boxes_.push_back(b);
      links_.push_back(link);
      break;  // one box collider per link
    }
  }
  box_poses_.resize(boxes_.size());
  for (int limb = 0; limb < 4; ++limb)
    for (const char* joint : kLimbJoints[limb])
      if (joint && model.FindActuated(joint) >= 0)
        limb_joints_[static_cast<size_t>(limb)].push_back(static_cast<size_t>(model.FindActuated(joint)));
  frozen_.assign(model.actuated_joints.size(), false);
  frozen_at_.assign(model.actuated_joints.size(), -1);
}

// BoxCollider::CheckCollisions: no separating axis among the 15 (each box's three, their nine
// cross products, not normalised) once each gap is widened by the tolerance.
bool SelfCollisionRule::Collide(const Box& a, const Eigen::Isometry3d& A, const Box& b,
                                const Eigen::Isometry3d& B) const {
  const Eigen::Vector3d r = B.translation() - A.translation();
  const Eigen::Matrix3d& RA = A.linear();
  const Eigen::Matrix3d& RB = B.linear();
  auto separates = [&](const Eigen::Vector3d& axis) {
    double reach = 0.0;
    for (int k = 0; k < 3; ++k)
      reach += std::abs(RA.col(k).dot(axis)) * a.half[k] + std::abs(RB.col(k).dot(axis)) * b.half[k];
    return std::abs(r.dot(axis)) + tolerance_m_ > reach;
  };
  for (int k = 0; k < 3; ++k)
    if (separates(RA.col(k)) || separates(RB.col(k))) return false;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (separates(RA.col(i).cross(RB.col(j)))) return false;
  return true;
}

void SelfCollisionRule::Freeze(int limb) {
  if (limb < 0) return;
  for (size_t joint : limb_joints_[static_cast<size_t>(limb)]) {
    if (frozen_at_[joint] >= 0 && step_ - frozen_at_[joint] <= refreeze_steps_) continue;
    frozen_at_[joint] = step_;
    frozen_[joint] = true;
  }
}

int SelfCollisionRule::Update(const std::vector<Eigen::Isometry3d>& T_WL) {
  ++step_;
  for (size_t i = 0; i < boxes_.size(); ++i)
    box_poses_[i] = T_WL[static_cast<size_t>(boxes_[i].link_slot)] * boxes_[i].T_LS;
  int pairs = 0;
  for (size_t i = 0; i < boxes_.size(); ++i)
    for (size_t j = i + 1; j < boxes_.size(); ++j) {
      const Box &a = boxes_[i], &b = boxes_[j];
      if (a.parent_box == static_cast<int>(j) || b.parent_box == static_cast<int>(i)) continue;
      if (!Collide(a, box_poses_[i], b, box_poses_[j])) continue;
      ++pairs;
      last_a_ = a.name;  // short names: no allocation (small-string buffers)
      last_b_ = b.name;
      Freeze(a.limb);
      Freeze(b.limb);
    }
  // UpdateSelfCollisions, after the analysis in the same cycle.
  for (size_t joint = 0; joint < frozen_at_.size(); ++joint) {
    if (frozen_at_[joint] < 0) continue;
    if (step_ - frozen_at_[joint] >= frozen_steps_) frozen_[joint] = false;
    if (step_ - frozen_at_[joint] >= refreeze_steps_) frozen_at_[joint] = -1;
  }
  return pairs;
}

void SelfCollisionRule::Reset() {
  std::fill(frozen_.begin(), frozen_.end(), false);
  std::fill(frozen_at_.begin(), frozen_at_.end(), -1);
}

SelfCollisionRule::State SelfCollisionRule::state() const { return State{step_, frozen_at_}; }

void SelfCollisionRule::set_state(const State& s) {
  step_ = s.step;
  for (size_t j = 0; j < frozen_at_.size() && j < s.frozen_at.size(); ++j) {
    frozen_at_[j] = s.frozen_at[j];
    frozen_[j] = frozen_at_[j] >= 0 && step_ - frozen_at_[j] < frozen_steps_;
  }
}

}  // namespace naowalk::sim
