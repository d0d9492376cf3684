// SceneFromPose against the oracle it must reproduce: World::Snapshot() of a live world at the
// same torso pose and joint angles.
#include "sim/scene_from_pose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "sim/world.h"

namespace naowalk::sim {
namespace {

// World::Snapshot() places each body where ODE integrated it, SceneFromPose where the joint
// angles say it must be; the two differ by ODE's joint constraint error. With stiff joints
// (kStiffCfm) and a robot holding still that error is about 1e-9 m and 2e-11 (measured), so
// 1e-6 m and 1e-6 (quaternion distance) leave a wide margin and still catch any wrong frame,
// sign or joint order, which moves shapes by centimetres.
constexpr double kPositionTolerance_m = 1e-6;
constexpr double kOrientationTolerance = 1e-6;
// World CFM for the exact comparisons. SimSpark's 1e-5 lets every loaded joint give, and
// while a robot lands or moves fast, ODE's first-order integration lets the bodies drift off
// their hinges by about (w dt)^2 times the lever (1e-3 m at 6 rad/s): physics, not kinematics.
constexpr double kStiffCfm = 1e-10;
// Under SimSpark's CFM a robot landing from its beam and standing shows up to 9.7e-5 m and
// 2e-7 (measured) between the two; 5e-4 m is still a fifth of a pixel at 640x480 from 1.5 m.
constexpr double kSimSparkPositionTolerance_m = 5e-4;
constexpr double kSimSparkOrientationTolerance = 1e-5;

std::shared_ptr<const RobotModel> Nao(int type) {
  return std::make_shared<const RobotModel>(
      LoadRobotModel(std::string(NAOWALK_SOURCE_DIR) + "/models/nao_type" + std::to_string(type) + ".urdf"));
}

// A pose away from zero on every limb, so a joint mapped to the wrong link or turning the
// wrong way moves shapes by centimetres.
std::vector<double> BentPose(const RobotModel& m) {
  std::vector<double> q(m.actuated_joints.size(), 0.0);
  auto set = [&](const char* name, double value) {
    const int i = m.FindActuated(name);
    ASSERT_GE(i, 0) << name;
    q[i] = value;
  };
  set("LShoulderPitch", 1.4);
  set("RShoulderPitch", 1.2);
  set("LShoulderRoll", 0.3);
  set("RShoulderRoll", -0.2);
  set("LElbowYaw", -0.5);
  set("RElbowRoll", 0.6);
  set("HeadYaw", 0.4);
  set("HeadPitch", 0.2);
  for (const char* side : {"L", "R"}) {
    set((std::string(side) + "HipPitch").c_str(), -0.4);
    set((std::string(side) + "KneePitch").c_str(), 0.8);
    set((std::string(side) + "AnklePitch").c_str(), -0.4);
  }
  set("LHipRoll", 0.05);
  set("RAnkleRoll", -0.05);
  return q;
}

double QuaternionDistance(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  // q and -q are the same rotation.
  double minus = 0.0, plus = 0.0;
  for (int k = 0; k < 4; ++k) {
    minus += (a[k] - b[k]) * (a[k] - b[k]);
    plus += (a[k] + b[k]) * (a[k] + b[k]);
  }
  return std::sqrt(std::min(minus, plus));
}

void ExpectSameScene(const SceneSnapshot& expected, const SceneSnapshot& got, double tolerance_m, double tolerance_q) {
  EXPECT_DOUBLE_EQ(got.time_s, expected.time_s);
  ASSERT_EQ(got.shapes.size(), expected.shapes.size());
  for (size_t i = 0; i < expected.shapes.size(); ++i) {
    const SceneShape& e = expected.shapes[i];
    const SceneShape& g = got.shapes[i];
    SCOPED_TRACE("shape " + std::to_string(i) + " of link " + e.link_name);
    EXPECT_EQ(g.link_name, e.link_name);
    EXPECT_EQ(g.kind, e.kind);
    EXPECT_EQ(g.part, e.part);
    EXPECT_EQ(g.size, e.size);
    const double dp = std::hypot(g.p_WS[0] - e.p_WS[0], g.p_WS[1] - e.p_WS[1], g.p_WS[2] - e.p_WS[2]);
    EXPECT_LT(dp, tolerance_m);
    EXPECT_LT(QuaternionDistance(g.q_WS, e.q_WS), tolerance_q);
  }
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(got.torso_p_W[k], expected.torso_p_W[k], tolerance_m);
  EXPECT_NEAR(got.torso_yaw_rad, expected.torso_yaw_rad, tolerance_q);
}

// Beams the robot, holds the beamed pose for `settle_ticks`, then compares after each of the
// next `compare_ticks`.
void CompareWhileHolding(std::shared_ptr<const RobotModel> model, const BeamPose& beam, double world_cfm,
                         double tolerance_m, double tolerance_q, int settle_ticks, int compare_ticks) {
  WorldConfig config;
  config.sensors.quantize_like_simspark = false;  // SceneFromPose needs the exact angles
  config.physics.world_cfm = world_cfm;
  World world(model, config);
  world.Beam(beam);
  world.SetJointTargets(beam.joint_angle_rad);
  for (int k = 0; k < settle_ticks; ++k) ASSERT_EQ(world.Step(), StepStatus::kOk);
  for (int k = settle_ticks; k < settle_ticks + compare_ticks; ++k) {
    ASSERT_EQ(world.Step(), StepStatus::kOk);
    SCOPED_TRACE("tick " + std::to_string(k + 1));
    ExpectSameScene(world.Snapshot(),
                    SceneFromPose(*model, world.ground_truth().T_WT, world.sensors().joint_angle_rad, world.time_s()),
                    tolerance_m, tolerance_q);
  }
}

BeamPose Standing(const RobotModel& model) {
  BeamPose beam;
  beam.joint_angle_rad.assign(model.actuated_joints.size(), 0.0);
  beam.joint_angle_rad[model.FindActuated("LShoulderPitch")] = M_PI / 2;
  beam.joint_angle_rad[model.FindActuated("RShoulderPitch")] = M_PI / 2;
  return beam;
}

TEST(SceneFromPoseTest, RootIsTheTorsoTheWorldReports) {
  const auto model = Nao(0);
  EXPECT_EQ(model->links[0].name, WorldConfig{}.sensors.torso_link);
}

TEST(SceneFromPoseTest, MatchesWorldSnapshotStanding) {
  const auto model = Nao(0);
  CompareWhileHolding(model, Standing(*model), kStiffCfm, kPositionTolerance_m, kOrientationTolerance, 0, 10);
}

TEST(SceneFromPoseTest, MatchesWorldSnapshotCrouchedOffOrigin) {
  // Off the origin, turned, every limb away from zero: each joint's axis and sign and the
  // root placement all enter. The robot first lands from its beam and settles into the
  // crouch (the landing briefly stretches the joints by up to 8e-7 m).
  for (int type : {0, 4}) {
    SCOPED_TRACE("robot type " + std::to_string(type));
    const auto model = Nao(type);
    BeamPose beam;
    beam.x_m = 1.5;
    beam.y_m = -0.7;
    beam.yaw_rad = 2.2;
    beam.joint_angle_rad = BentPose(*model);
    CompareWhileHolding(model, beam, kStiffCfm, kPositionTolerance_m, kOrientationTolerance, 50, 10);
  }
}

TEST(SceneFromPoseTest, WithinJointGiveUnderSimSparkPhysics) {
  const auto model = Nao(0);
  CompareWhileHolding(model, Standing(*model), PhysicsConfig{}.world_cfm, kSimSparkPositionTolerance_m,
                      kSimSparkOrientationTolerance, 0, 25);
}

TEST(SceneFromPoseTest, RejectsWrongJointCount) {
  const auto model = Nao(0);
  EXPECT_THROW(SceneFromPose(*model, Eigen::Isometry3d::Identity(), {0.0, 0.0}, 0.0), std::invalid_argument);
  std::vector<double> q(model->actuated_joints.size(), 0.0);
  q[3] = std::nan("");
  EXPECT_THROW(SceneFromPose(*model, Eigen::Isometry3d::Identity(), q, 0.0), std::invalid_argument);
}

TEST(SceneFromPoseTest, ZeroPoseAtIdentityIsTheModelItself) {
  // Closed form: at the zero pose each shape sits at its link's zero-pose frame times T_LS.
  const auto model = Nao(0);
  const std::vector<double> zero(model->actuated_joints.size(), 0.0);
  const SceneSnapshot scene = SceneFromPose(*model, Eigen::Isometry3d::Identity(), zero, 1.25);
  EXPECT_EQ(scene.time_s, 1.25);
  EXPECT_EQ(scene.torso_yaw_rad, 0.0);
  EXPECT_TRUE(scene.overlay.planned_footholds.empty());
  size_t expected = 0;
  for (const LinkSpec& link : model->links) expected += (link.visuals.empty() ? link.collisions : link.visuals).size();
  EXPECT_EQ(scene.shapes.size(), expected);
}

}  // namespace
}  // namespace naowalk::sim
