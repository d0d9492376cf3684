// The loaded Nao models against the numbers of ../shared/reference/nao_simspark.md.
#include "sim/robot_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace naowalk::sim {
namespace {

constexpr double kMassTolerance = 1e-4;    // kg, the issue's tolerance on 4.6071
constexpr double kLengthTolerance = 1e-6;  // m, the reference quotes 5-6 decimals
constexpr double kDeg = M_PI / 180.0;

std::string ModelPath(int type) {
  return std::string(NAOWALK_SOURCE_DIR) + "/models/nao_type" + std::to_string(type) + ".urdf";
}

// Lowest point of any foot box below the torso frame, zero pose.
double SoleDepth(const RobotModel& model) {
  const auto T = model.LinkPosesInRoot({});
  double lowest = 0;
  for (const char* foot : {"lfoot", "rfoot"}) {
    const int i = model.FindLink(foot);
    const auto& box = model.links[i].collisions.at(0);
    lowest = std::min(lowest, (T[i] * box.T_LS).translation().z() - 0.5 * box.size.z());
  }
  return -lowest;
}

double JointHeightAboveSole(const RobotModel& model, const char* joint) {
  const auto T = model.LinkPosesInRoot({});
  const JointSpec& j = model.joints[model.FindJoint(joint)];
  return (T[j.parent_link] * j.T_PJ).translation().z() + SoleDepth(model);
}

TEST(RobotModelTest, Type0HasSimSparkBodiesJointsAndMass) {
  const RobotModel model = LoadRobotModel(ModelPath(0));
  EXPECT_EQ(model.links.size(), 23u);
  EXPECT_EQ(model.joints.size(), 22u);
  EXPECT_EQ(model.actuated_joints.size(), 22u);
  EXPECT_NEAR(model.total_mass_kg, 4.6071, kMassTolerance);
  EXPECT_EQ(model.links[0].name, "torso");
  // Torso inertia as ODE's dMassSetBoxTotal gives it (reference §1.2).
  EXPECT_NEAR(model.links[0].I_C(0, 0), 4.300e-3, 1e-6);
  EXPECT_NEAR(model.links[0].I_C(2, 2), 2.029e-3, 1e-6);
}

TEST(RobotModelTest, ZeroPoseHeightsMatchReference) {
  const RobotModel model = LoadRobotModel(ModelPath(0));
  EXPECT_NEAR(SoleDepth(model), 0.385, kLengthTolerance);
  EXPECT_NEAR(JointHeightAboveSole(model, "LHipPitch"), 0.270, kLengthTolerance);
  EXPECT_NEAR(JointHeightAboveSole(model, "LKneePitch"), 0.150, kLengthTolerance);
  EXPECT_NEAR(JointHeightAboveSole(model, "LAnklePitch"), 0.050, kLengthTolerance);
  EXPECT_NEAR(JointHeightAboveSole(model, "LAnkleRoll"), 0.045, kLengthTolerance);
  const Eigen::Vector3d com = model.ComInRoot({});
  // Reference: (0, 0.0163, -0.0788) in SimSpark axes = (0.0163, 0, -0.0788) in ROS axes.
  EXPECT_NEAR(com.x(), 0.0163, 1e-4);
  EXPECT_NEAR(com.y(), 0.0, 1e-9);
  EXPECT_NEAR(com.z(), -0.0788, 1e-4);
}

// Reference §1.3 limits in SimSpark's sign, and the sign relation of §1.10.
struct LimitRow {
  const char* joint;
  double lower_ss_deg, upper_ss_deg;
  int sign;
};
const LimitRow kLimits[] = {
    {"HeadYaw", -120, 120, 1},         {"HeadPitch", -45, 45, -1},   {"LShoulderPitch", -120, 120, -1},
    {"RShoulderPitch", -120, 120, -1}, {"LShoulderRoll", -1, 95, 1}, {"RShoulderRoll", -95, 1, 1},
    {"LElbowYaw", -120, 120, 1},       {"RElbowYaw", -120, 120, 1},  {"LElbowRoll", -90, 1, 1},
    {"RElbowRoll", -1, 90, 1},         {"LHipYawPitch", -90, 1, 1},  {"RHipYawPitch", -90, 1, 1},
    {"LHipRoll", -25, 45, 1},          {"RHipRoll", -45, 25, 1},     {"LHipPitch", -25, 100, -1},
    {"RHipPitch", -25, 100, -1},       {"LKneePitch", -130, 1, -1},  {"RKneePitch", -130, 1, -1},
    {"LAnklePitch", -45, 75, -1},      {"RAnklePitch", -45, 75, -1}, {"LAnkleRoll", -45, 25, 1},
    {"RAnkleRoll", -25, 45, 1},
};

TEST(RobotModelTest, LimitsSpeedsAndEffortMatchReference) {
  const RobotModel model = LoadRobotModel(ModelPath(0));
  for (const LimitRow& row : kLimits) {
    SCOPED_TRACE(row.joint);
    const int j = model.FindJoint(row.joint);
    ASSERT_GE(j, 0);
    const double lo = row.sign > 0 ? row.lower_ss_deg : -row.upper_ss_deg;
    const double hi = row.sign > 0 ? row.upper_ss_deg : -row.lower_ss_deg;
    EXPECT_NEAR(model.joints[j].lower_rad, lo * kDeg, 1e-12);
    EXPECT_NEAR(model.joints[j].upper_rad, hi * kDeg, 1e-12);
    EXPECT_DOUBLE_EQ(model.joints[j].velocity_limit_radps, 6.1395);
    EXPECT_DOUBLE_EQ(model.joints[j].effort_limit_nm, 10.0);
  }
}

// Everything that is not a per-type parameter must be identical across types.
TEST(RobotModelTest, TypesDifferExactlyWhereTheTypeTableSays) {
  const RobotModel base = LoadRobotModel(ModelPath(0));
  for (int type = 1; type <= 4; ++type) {
    SCOPED_TRACE("type " + std::to_string(type));
    const RobotModel m = LoadRobotModel(ModelPath(type));
    EXPECT_NEAR(m.total_mass_kg, 4.6071, kMassTolerance);
    std::map<std::string, Eigen::Vector3d> origin_delta;
    for (const JointSpec& j : m.joints) {
      const int b = base.FindJoint(j.name);
      if (b < 0) {
        EXPECT_EQ(type, 4) << j.name;  // only type 4 adds joints (the toes)
        continue;
      }
      const Eigen::Vector3d d = j.T_PJ.translation() - base.joints[b].T_PJ.translation();
      if (d.norm() > 1e-12) origin_delta[j.name] = d;
      const bool ankle_speed_changes = type == 2 && (j.name.find("Ankle") != std::string::npos);
      if (!ankle_speed_changes) {
        EXPECT_DOUBLE_EQ(j.velocity_limit_radps, 6.1395) << j.name;
      }
    }
    std::map<std::string, Eigen::Vector3d> expected;
    auto both = [&](const char* suffix, Eigen::Vector3d left) {
      expected[std::string("L") + suffix] = left;
      expected[std::string("R") + suffix] = Eigen::Vector3d(left.x(), -left.y(), left.z());
    };
    if (type == 1) {
      both("ElbowYaw", {0.10664 - 0.07, 0, 0});
      both("KneePitch", {0, 0, -(0.05832 - 0.04)});
      both("AnklePitch", {0, 0, -(0.07332 - 0.055)});
    } else if (type == 3) {
      both("ElbowYaw", {0.125736848 - 0.07, 0, 0});
      both("HipYawPitch", {0, 0.072954143 - 0.055, 0});
      both("KneePitch", {0, 0, -(0.067868424 - 0.04)});
      both("AnklePitch", {0, 0, -(0.082868424 - 0.055)});
    } else if (type == 4) {
      both("AnkleRoll", {-0.0177588, 0, 0});
    } else if (type == 2) {
      const RobotModel& t2 = m;
      EXPECT_DOUBLE_EQ(t2.joints[t2.FindJoint("LAnklePitch")].velocity_limit_radps, 8.80667);
      EXPECT_DOUBLE_EQ(t2.joints[t2.FindJoint("LAnkleRoll")].velocity_limit_radps, 3.47234);
    }
    EXPECT_EQ(origin_delta.size(), expected.size());
    for (const auto& [name, delta] : expected) {
      ASSERT_TRUE(origin_delta.count(name)) << name;
      EXPECT_NEAR((origin_delta[name] - delta).norm(), 0.0, 1e-6) << name;
    }
  }
}

TEST(RobotModelTest, LongerLegTypesStandTaller) {
  EXPECT_NEAR(SoleDepth(LoadRobotModel(ModelPath(1))), 0.42164, 1e-5);
  EXPECT_NEAR(SoleDepth(LoadRobotModel(ModelPath(3))), 0.44074, 1e-5);
  const RobotModel toe = LoadRobotModel(ModelPath(4));
  EXPECT_EQ(toe.links.size(), 25u);
  EXPECT_GE(toe.FindJoint("LToePitch"), 0);
}

// ---- Bad input: each problem has its own clear message and no crash. ----

std::string Robot(const std::string& body) { return "<robot name=\"r\">" + body + "</robot>"; }
const std::string kGoodLink =
    "<link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" "
    "ixz=\"0\" iyz=\"0\"/></inertial></link>";
std::string Link(const std::string& name, const std::string& extra = "", double mass = 1.0) {
  return "<link name=\"" + name + "\"><inertial><mass value=\"" + std::to_string(mass) +
         "\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>" + extra + "</link>";
}

void ExpectModelError(const std::string& xml, const std::string& fragment) {
  try {
    ParseRobotModel(xml, "test.urdf");
    FAIL() << "expected ModelError containing " << fragment;
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.urdf"), std::string::npos) << e.what();
  }
}

TEST(RobotModelBadInputTest, MissingFile) {
  try {
    LoadRobotModel("/nonexistent/robot.urdf");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos);
  }
}

TEST(RobotModelBadInputTest, MalformedXml) { ExpectModelError("<robot name=\"r\"><link", "parse error"); }

TEST(RobotModelBadInputTest, LinkWithoutInertial) {
  ExpectModelError(Robot("<link name=\"bare\"/>"), "link 'bare': expected an <inertial>");
}

TEST(RobotModelBadInputTest, ZeroAndNegativeMass) {
  ExpectModelError(Robot(Link("m0", "", 0.0)), "link 'm0': <mass value>: expected a positive");
  ExpectModelError(Robot(Link("mneg", "", -2.0)), "link 'mneg': <mass value>: expected a positive");
}

TEST(RobotModelBadInputTest, UnsupportedJointTypes) {
  for (const char* type : {"planar", "floating", "prismatic"}) {
    SCOPED_TRACE(type);
    const std::string joint = std::string("<joint name=\"j\" type=\"") + type +
                              "\"><parent link=\"a\"/><child link=\"b\"/>"
                              "<limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>";
    ExpectModelError(Robot(Link("a") + Link("b") + joint),
                     std::string("joint 'j': type: expected revolute, continuous or fixed, got ") + type);
  }
}

TEST(RobotModelBadInputTest, MeshGeometry) {
  ExpectModelError(Robot(Link("a", "<collision><geometry><mesh filename=\"x.stl\"/></geometry></collision>")),
                   "expected a box, sphere, cylinder or capsule geometry, got a mesh");
}

TEST(RobotModelBadInputTest, CapsuleConventionIsHonoured) {
  const RobotModel m = ParseRobotModel(
      Robot(
          Link("a",
               "<collision name=\"capsule\"><geometry><cylinder radius=\"0.1\" length=\"0.3\"/></geometry></collision>"
               "<collision><geometry><cylinder radius=\"0.2\" length=\"0.5\"/></geometry></collision>")),
      "test.urdf");
  ASSERT_EQ(m.links[0].collisions.size(), 2u);
  EXPECT_EQ(m.links[0].collisions[0].kind, ShapeKind::kCapsule);
  EXPECT_EQ(m.links[0].collisions[1].kind, ShapeKind::kCylinder);
}

}  // namespace
}  // namespace naowalk::sim
