// The walk engine carries its own description of the robot (walk/leg_kinematics.h: geometry,
// joint limits, masses) so that walk/ stays free of URDF and ODE. These tests hold it to the
// models the world loads (models/nao_type*.urdf), for all five robot types: the same sole pose
// for any leg angles, the same joint limits, the same masses and the same centre of mass.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "sim/robot_model.h"
#include "tools/loop/paper_controller.h"
#include "walk/leg_kinematics.h"
#include "walk/nao_joints.h"

namespace naowalk {
namespace {

constexpr double kPoseToleranceM = 1e-9;
constexpr double kMassToleranceKg = 1e-6;
constexpr double kComToleranceM = 1e-6;

sim::RobotModel LoadType(int type) {
  return sim::LoadRobotModel(std::string(NAOWALK_SOURCE_DIR) + "/models/nao_type" + std::to_string(type) + ".urdf");
}

const char* kFootLink[2] = {"lfoot", "rfoot"};

// Random angles inside the model's limits for every actuated joint (toes at zero).
std::vector<double> RandomPose(const sim::RobotModel& model, std::mt19937_64& rng) {
  std::vector<double> q(model.actuated_joints.size(), 0.0);
  for (size_t i = 0; i < q.size(); ++i) {
    const sim::JointSpec& j = model.joints[model.actuated_joints[i]];
    if (j.name.find("Toe") != std::string::npos) continue;
    q[i] = std::uniform_real_distribution<double>(j.lower_rad, j.upper_rad)(rng);
  }
  return q;
}

walk::JointVector ToEngineOrder(const sim::RobotModel& model, const std::vector<double>& q) {
  walk::JointVector out{};
  for (int j = 0; j < walk::kJointCount; ++j) {
    const int i = model.FindActuated(walk::kJointNames[j]);
    EXPECT_GE(i, 0) << model.source << ": no joint " << walk::kJointNames[j];
    if (i >= 0) out[j] = q[i];
  }
  return out;
}

class RobotDescription : public ::testing::TestWithParam<int> {};

TEST_P(RobotDescription, SolePoseMatchesTheModelForRandomLegAngles) {
  const int type = GetParam();
  const sim::RobotModel model = LoadType(type);
  const walk::LegGeometry geometry = walk::LegGeometry::ForRobotType(type);
  std::mt19937_64 rng(type + 1);
  for (int trial = 0; trial < 50; ++trial) {
    const std::vector<double> q = RandomPose(model, rng);
    const walk::JointVector q_engine = ToEngineOrder(model, q);
    const std::vector<Eigen::Isometry3d> links = model.LinkPosesInRoot(q);
    for (walk::Foot foot : {walk::Foot::kLeft, walk::Foot::kRight}) {
      walk::LegAngles leg;
      for (int j = 0; j < 6; ++j) leg[j] = q_engine[walk::FirstLegJoint(foot) + j];
      const walk::Pose3 sole = walk::LegForwardKinematics(geometry, foot, leg);
      const int link = model.FindLink(kFootLink[foot == walk::Foot::kLeft ? 0 : 1]);
      ASSERT_GE(link, 0);
      // The engine's sole point is in the foot (ankle-roll) link frame at roll_to_sole.
      const Eigen::Vector3d roll_to_sole(geometry.roll_to_sole.x(), 0.0, geometry.roll_to_sole.z());
      const Eigen::Vector3d p_model = links[link] * roll_to_sole;
      EXPECT_LT((sole.p - p_model).norm(), kPoseToleranceM) << "type " << type << " trial " << trial;
      EXPECT_LT((sole.R - links[link].rotation()).norm(), kPoseToleranceM) << "type " << type;
    }
  }
}

TEST_P(RobotDescription, SoleIsTheBottomOfTheFootBox) {
  const int type = GetParam();
  const sim::RobotModel model = LoadType(type);
  const walk::LegGeometry geometry = walk::LegGeometry::ForRobotType(type);
  const sim::LinkSpec& foot = model.links[model.FindLink("lfoot")];
  ASSERT_FALSE(foot.collisions.empty());
  const sim::CollisionShape& box = foot.collisions.front();
  ASSERT_EQ(box.kind, sim::ShapeKind::kBox);
  EXPECT_NEAR(box.T_LS.translation().z() - 0.5 * box.size.z(), geometry.roll_to_sole.z(), kPoseToleranceM);
}

TEST_P(RobotDescription, LegJointLimitsMatchTheModel) {
  const int type = GetParam();
  const sim::RobotModel model = LoadType(type);
  const walk::LegGeometry geometry = walk::LegGeometry::ForRobotType(type);
  for (walk::Foot foot : {walk::Foot::kLeft, walk::Foot::kRight}) {
    const walk::LegAngles lo = geometry.QMin(foot), hi = geometry.QMax(foot);
    for (int j = 0; j < 6; ++j) {
      const char* name = walk::kJointNames[walk::FirstLegJoint(foot) + j];
      const sim::JointSpec& spec = model.joints[model.FindJoint(name)];
      EXPECT_NEAR(spec.lower_rad, lo[j], 1e-9) << "type " << type << " " << name;
      EXPECT_NEAR(spec.upper_rad, hi[j], 1e-9) << "type " << type << " " << name;
    }
  }
}

TEST_P(RobotDescription, MassesMatchTheModel) {
  const int type = GetParam();
  const sim::RobotModel model = LoadType(type);
  EXPECT_NEAR(model.total_mass_kg, walk::kNaoTotalMassKg, kMassToleranceKg);
  double legs = 0.0;
  for (const sim::LinkSpec& link : model.links) {
    if (link.part == sim::BodyPart::kLeg || link.part == sim::BodyPart::kFoot) legs += link.mass_kg;
  }
  EXPECT_NEAR(legs, walk::kNaoLegsMassKg, kMassToleranceKg) << "type " << type;
  EXPECT_NEAR(model.total_mass_kg - legs, walk::kNaoUpperBodyMassKg, kMassToleranceKg) << "type " << type;
}

TEST_P(RobotDescription, CentreOfMassMatchesTheModelForRandomPoses) {
  const int type = GetParam();
  const sim::RobotModel model = LoadType(type);
  const walk::LegGeometry geometry = walk::LegGeometry::ForRobotType(type);
  std::mt19937_64 rng(100 + type);
  for (int trial = 0; trial < 50; ++trial) {
    const std::vector<double> q = RandomPose(model, rng);
    const Eigen::Vector3d engine = walk::RobotComInTorso(geometry, ToEngineOrder(model, q));
    EXPECT_LT((engine - model.ComInRoot(q)).norm(), kComToleranceM) << "type " << type << " trial " << trial;
  }
}

// The paper controller takes its geometry from the model, whatever the walk parameters say.
TEST_P(RobotDescription, ControllerGeometryComesFromTheModel) {
  const int type = GetParam();
  const sim::RobotModel model = LoadType(type);
  const walk::LegGeometry same = loop::LegGeometryOfModel(model, type);
  EXPECT_EQ(same.robot_type, type);
  const int other = type == 1 ? 3 : 1;  // types 1 and 3 have legs of their own
  const walk::LegGeometry from_model = loop::LegGeometryOfModel(model, other);
  const walk::LegGeometry expected = walk::LegGeometry::ForRobotType(type);
  EXPECT_EQ(from_model.hip_to_knee, expected.hip_to_knee) << "type " << type;
  EXPECT_EQ(from_model.ankle_to_roll, expected.ankle_to_roll) << "type " << type;
  EXPECT_EQ(from_model.p_T_hip, expected.p_T_hip) << "type " << type;
  walk::WalkParams params;
  params.robot_type = other;
  EXPECT_NO_THROW(loop::PaperWalkController(model, params));
}

TEST(RobotDescription, ModelWithoutANaoLegIsRejectedByName) {
  sim::RobotModel model = LoadType(0);
  model.joints[model.FindJoint("LKneePitch")].name = "LKnee";
  model.source = "odd.urdf";
  try {
    loop::LegGeometryOfModel(model, 0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "odd.urdf: expected joint 'LKneePitch' of a Nao leg, got no such joint");
  }
}

INSTANTIATE_TEST_SUITE_P(AllRobotTypes, RobotDescription, ::testing::Values(0, 1, 2, 3, 4));

}  // namespace
}  // namespace naowalk
