// Where a beam puts the robot, without a simulator: the given torso position and heading, and
// otherwise the lowest collision point at the clearance above the ground, at any heading.
#include "sim/beam.h"

#include <gtest/gtest.h>

#include <cmath>

namespace naowalk::sim {
namespace {

constexpr double kExact = 1e-12;  // rounding of a few rigid transforms

const RobotModel& Nao() {
  static const RobotModel model = LoadRobotModel(std::string(NAOWALK_SOURCE_DIR) + "/models/nao_type0.urdf");
  return model;
}

// The lowest point of every collision shape, from the shapes' corners and ends (boxes and
// capsules: an independent computation of what LowestCollisionPointZ returns).
double LowestPointBySampling(const RobotModel& model, const std::vector<Eigen::Isometry3d>& T_WL) {
  double lowest = HUGE_VAL;
  for (size_t i = 0; i < model.links.size(); ++i) {
    for (const CollisionShape& shape : model.links[i].collisions) {
      const Eigen::Isometry3d T = T_WL[i] * shape.T_LS;
      if (shape.kind == ShapeKind::kBox) {
        for (int corner = 0; corner < 8; ++corner) {
          const Eigen::Vector3d c(corner & 1 ? 0.5 : -0.5, corner & 2 ? 0.5 : -0.5, corner & 4 ? 0.5 : -0.5);
          lowest = std::min(lowest, (T * c.cwiseProduct(shape.size)).z());
        }
      } else if (shape.kind == ShapeKind::kSphere) {
        lowest = std::min(lowest, T.translation().z() - shape.size.x());
      } else if (shape.kind == ShapeKind::kCapsule) {
        for (double end : {-0.5, 0.5})
          lowest = std::min(lowest, (T * Eigen::Vector3d(0, 0, end * shape.size.y())).z() - shape.size.x());
      } else {
        ADD_FAILURE() << "the Nao has no cylinders; extend this oracle";
      }
    }
  }
  return lowest;
}

TEST(BeamTest, LowestShapeSitsAtTheClearanceWhateverTheHeading) {
  const RobotModel& model = Nao();
  BeamPose pose;
  pose.joint_angle_rad.assign(model.actuated_joints.size(), 0.0);
  pose.joint_angle_rad[model.FindActuated("LKneePitch")] = 0.6;  // one leg bent: the other is lowest
  pose.joint_angle_rad[model.FindActuated("LHipPitch")] = -0.3;
  double torso_z = 0.0;
  for (double yaw : {0.0, 0.7, -2.5}) {
    pose.yaw_rad = yaw;
    pose.x_m = 1.5;
    pose.y_m = -0.25;
    const auto T_WL = BeamLinkPoses(model, pose);
    EXPECT_NEAR(LowestPointBySampling(model, T_WL), pose.clearance_m, kExact) << yaw;
    const Eigen::Isometry3d& T_WT = T_WL[0];
    EXPECT_NEAR(T_WT.translation().x(), 1.5, kExact);
    EXPECT_NEAR(T_WT.translation().y(), -0.25, kExact);
    EXPECT_NEAR(std::atan2(T_WT.linear()(1, 0), T_WT.linear()(0, 0)), yaw, kExact);
    if (yaw == 0.0) torso_z = T_WT.translation().z();
    EXPECT_NEAR(T_WT.translation().z(), torso_z, kExact) << "height depends on heading";
  }
}

TEST(BeamTest, ZeroPoseStandsAtTheModelsHeightAndAGivenHeightIsKept) {
  const RobotModel& model = Nao();
  BeamPose pose;
  const auto T_WL = BeamLinkPoses(model, pose);
  // README: the torso centre 0.385 m above the soles at the zero pose.
  EXPECT_NEAR(T_WL[0].translation().z(), 0.385 + pose.clearance_m, 0.001);
  pose.torso_z_m = 0.5;
  EXPECT_EQ(BeamLinkPoses(model, pose)[0].translation().z(), 0.5);
  // Each link sits where the model's kinematics put it relative to the torso.
  const auto T_root_L = model.LinkPosesInRoot(std::vector<double>(model.actuated_joints.size(), 0.0));
  const auto T_high = BeamLinkPoses(model, pose);
  for (size_t i = 0; i < model.links.size(); ++i)
    EXPECT_TRUE((T_high[0].inverse() * T_high[i]).isApprox(T_root_L[i], kExact)) << model.links[i].name;
}

}  // namespace
}  // namespace naowalk::sim
