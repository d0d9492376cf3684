// The server's self-collision rule (sim/self_collision_rule.h) on its own and in the world.
#include "sim/self_collision_rule.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/world.h"
#include "sim/world_test_util.h"

namespace naowalk::sim {
namespace {

// Each rule link at its pose of the model's zero pose; `moved` shifted by `shift` (world frame)
// and turned by `turn_rad` about an oblique axis of its own (so that no axis of it stays parallel
// to another box's: see the parallel case below).
std::vector<Eigen::Isometry3d> Poses(const RobotModel& model, const SelfCollisionRule& rule, int moved = -1,
                                     const Eigen::Vector3d& shift = Eigen::Vector3d::Zero(), double turn_rad = 0.0) {
  const std::vector<Eigen::Isometry3d> T = model.LinkPosesInRoot({});
  std::vector<Eigen::Isometry3d> poses;
  for (int link : rule.links()) {
    Eigen::Isometry3d pose = T[static_cast<size_t>(link)];
    if (link == moved)
      pose = Eigen::Translation3d(shift) * pose * Eigen::AngleAxisd(turn_rad, Eigen::Vector3d(1, 2, 3).normalized());
    poses.push_back(pose);
  }
  return poses;
}

// In the air, legs free, pitched apart and the left knee bent, so that shanks rolled into each
// other are turned well apart (rolling alone keeps their axes parallel: no foul).
BeamPose LegsApartInTheAir(const RobotModel& model) {
  BeamPose beam;
  beam.torso_z_m = 1.0;
  beam.joint_angle_rad.assign(model.actuated_joints.size(), 0.0);
  beam.joint_angle_rad[static_cast<size_t>(model.FindActuated("LHipPitch"))] = -0.1;
  beam.joint_angle_rad[static_cast<size_t>(model.FindActuated("RHipPitch"))] = 0.1;
  beam.joint_angle_rad[static_cast<size_t>(model.FindActuated("LKneePitch"))] = 0.75;
  return beam;
}

TEST(SelfCollisionRule, BoxesOverlappingByMoreThanTheToleranceFreezeBothLimbsForASecond) {
  const auto model = testing::Nao(0);
  SelfCollisionRuleConfig config;
  SelfCollisionRule rule(*model, config, 0.02);
  ASSERT_EQ(rule.links().size(), 11u);  // torso, 4 arm and 6 leg boxes (no toes on type 0)
  // At the zero pose nothing collides.
  EXPECT_EQ(rule.Update(Poses(*model, rule)), 0);
  const int lthigh = model->FindLink("lthigh"), rthigh = model->FindLink("rthigh");
  const Eigen::Vector3d gap = model->LinkPosesInRoot({})[static_cast<size_t>(rthigh)].translation() -
                              model->LinkPosesInRoot({})[static_cast<size_t>(lthigh)].translation();
  // The left thigh moved onto the right one and turned 1.2 rad (no axis near another's: the
  // server's test adds its tolerance to every axis, even the cross products of nearly parallel
  // ones, so boxes must be turned well apart to collide; parallel ones never do, below).
  EXPECT_EQ(rule.Update(Poses(*model, rule, lthigh, gap, 1.2)), 1);
  EXPECT_EQ(rule.last_pair_a(), "lthigh");
  EXPECT_EQ(rule.last_pair_b(), "rthigh");
  for (const char* joint : {"LHipRoll", "LAnkleRoll", "RHipPitch", "RHipYawPitch"})
    EXPECT_TRUE(rule.frozen(static_cast<size_t>(model->FindActuated(joint)))) << joint;
  for (const char* joint : {"HeadYaw", "LShoulderPitch", "RElbowRoll"})
    EXPECT_FALSE(rule.frozen(static_cast<size_t>(model->FindActuated(joint)))) << joint;
  const size_t hip = static_cast<size_t>(model->FindActuated("LHipRoll"));
  // Still colliding: frozen for 50 steps (1 s) from the step it froze, then thawed for 101 steps
  // (the thaw, 2 s, and the step that frees it), in which it cannot freeze again; then it does.
  int frozen_steps = 1, thawed_steps = 0;
  for (int k = 0; k < 300 && !(thawed_steps > 0 && rule.frozen(hip)); ++k) {
    rule.Update(Poses(*model, rule, lthigh, gap, 1.2));
    (rule.frozen(hip) ? frozen_steps : thawed_steps) += 1;
  }
  // Thawed on the 50th step after the freeze; free for refreezing once 150 steps have passed, in
  // the update after the one that counts them (the server's strict `>` then its reset).
  EXPECT_EQ(frozen_steps, 51);  // the refreeze included
  EXPECT_EQ(thawed_steps, 101);
  EXPECT_TRUE(rule.frozen(hip));
  // A paused game thaws everything.
  rule.Reset();
  EXPECT_FALSE(rule.frozen(hip));
}

TEST(SelfCollisionRule, TheToleranceAndTheExcludedPairsAreTheServers) {
  const auto model = testing::Nao(0);
  SelfCollisionRule rule(*model, SelfCollisionRuleConfig{}, 0.02);
  const int lthigh = model->FindLink("lthigh"), rthigh = model->FindLink("rthigh");
  const auto T = model->LinkPosesInRoot({});
  const Eigen::Vector3d gap =
      T[static_cast<size_t>(rthigh)].translation() - T[static_cast<size_t>(lthigh)].translation();
  // The thigh box is 0.07 m wide in y: its centre this far left of the other's overlaps it by
  // `overlap_m` there (less once turned).
  const auto left_by = [&](double overlap_m) -> Eigen::Vector3d {
    return gap - Eigen::Vector3d(0, 0.07 - overlap_m, 0);
  };
  EXPECT_EQ(rule.Update(Poses(*model, rule, lthigh, left_by(0.06), 1.2)), 1);
  rule.Reset();
  EXPECT_EQ(rule.Update(Poses(*model, rule, lthigh, left_by(0.03), 1.2)), 0);
  // Boxes with a parallel axis never collide: a zero cross product passes as a separating axis
  // (BoxCollider::CheckSeparatingPlane adds the tolerance to |r . 0|). So legs that only roll
  // into each other, their x axes parallel, are no foul; legs pitched apart are.
  rule.Reset();
  EXPECT_EQ(rule.Update(Poses(*model, rule, lthigh, gap, 0.0)), 0);
  // A thigh inside the torso is no foul (addNotCollideWithColliderName).
  rule.Reset();
  const int torso = model->FindLink("torso");
  const Eigen::Vector3d up = T[static_cast<size_t>(torso)].translation() - T[static_cast<size_t>(lthigh)].translation();
  EXPECT_EQ(rule.Update(Poses(*model, rule, lthigh, up, 1.2)), 0);
}

// In the world: legs driven to cross stop at the freeze, whatever is sent, for 50 steps; the
// GA walk's kind of motion (legs apart) never freezes anything (the golden runs hold it).
TEST(SelfCollisionRule, AWorldFreezesTheCrossedLegsMotors) {
  const auto model = testing::Nao(0);
  WorldConfig config;
  World world(model, config, 1);
  const BeamPose beam = LegsApartInTheAir(*model);
  world.Beam(beam);
  const size_t lroll = static_cast<size_t>(model->FindActuated("LHipRoll"));
  const size_t rroll = static_cast<size_t>(model->FindActuated("RHipRoll"));
  std::vector<double> v(model->actuated_joints.size(), 0.0), q;
  int first_freeze = -1;
  double angle_at_freeze = 0.0;
  for (int k = 0; k < 60 && first_freeze < 0; ++k) {
    v[lroll] = -1.0;  // each leg towards the other
    v[rroll] = 1.0;
    world.SetJointVelocityCommands(v);
    world.Step();
    if (world.joint_frozen(lroll)) {
      first_freeze = k;
      world.joint_angles(&q);
      angle_at_freeze = q[lroll];
    }
  }
  ASSERT_GE(first_freeze, 0) << "the legs never collided";
  EXPECT_TRUE(world.joint_frozen(rroll));
  EXPECT_GT(world.self_collisions(), 0);
  // Frozen: the commands still sent move the hip roll by no more than the swing it had.
  for (int k = 0; k < 48; ++k) {
    world.SetJointVelocityCommands(v);
    world.Step();
    EXPECT_TRUE(world.joint_frozen(lroll)) << k;
  }
  world.joint_angles(&q);
  EXPECT_LT(std::abs(q[lroll] - angle_at_freeze), 0.03) << "moved while frozen";
  // Without the rule the same commands cross the legs much further.
  WorldConfig no_rule;
  no_rule.self_collision_rule.enabled = false;
  World free_world(model, no_rule, 1);
  free_world.Beam(beam);
  for (int k = 0; k <= first_freeze + 48; ++k) {
    free_world.SetJointVelocityCommands(v);
    free_world.Step();
  }
  std::vector<double> q_free;
  free_world.joint_angles(&q_free);
  EXPECT_LT(q_free[lroll], q[lroll] - 0.15);  // on to its limit, -0.436 rad
  // SetSelfCollisionRuleActive(false), a paused game: all thaws.
  world.SetSelfCollisionRuleActive(false);
  EXPECT_FALSE(world.joint_frozen(lroll));
  std::printf(
      "self-collision rule: legs crossing at 1 rad/s froze at step %d, hip roll %.3f rad; without the rule "
      "%.3f rad 48 steps later\n",
      first_freeze, angle_at_freeze, q_free[lroll]);
}

TEST(SelfCollisionRule, ASavedWorldContinuesItsFreezeBitForBit) {
  const auto model = testing::Nao(0);
  World a(model, WorldConfig{}, 1), b(model, WorldConfig{}, 1);
  const BeamPose beam = LegsApartInTheAir(*model);
  a.Beam(beam);
  std::vector<double> v(model->actuated_joints.size(), 0.0);
  v[static_cast<size_t>(model->FindActuated("LHipRoll"))] = -1.0;
  v[static_cast<size_t>(model->FindActuated("RHipRoll"))] = 1.0;
  for (int k = 0; k < 40; ++k) {
    a.SetJointVelocityCommands(v);
    a.Step();
  }
  b.RestoreState(a.SaveState());
  for (int k = 0; k < 80; ++k) {
    a.SetJointVelocityCommands(v);
    b.SetJointVelocityCommands(v);
    a.Step();
    b.Step();
    ASSERT_EQ(a.joint_frozen(static_cast<size_t>(model->FindActuated("LHipRoll"))),
              b.joint_frozen(static_cast<size_t>(model->FindActuated("LHipRoll"))));
  }
  EXPECT_EQ(a.trajectory_hash(), b.trajectory_hash());
}

}  // namespace
}  // namespace naowalk::sim
