// naowalk agent's reading of SimSpark: the parser on every recorded server message, its
// strictness, and the proof that a perception converts to exactly what naowalk's world reports:
// (1) the recorded standing perceptions against naowalk's world standing in the same pose,
// (2) naowalk's own walk written as server messages and read back, tick by tick.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "sim/world.h"
#include "tests/agent_support.h"
#include "tools/agent/messages.h"
#include "tools/agent/perception.h"
#include "tools/loop/closed_loop.h"
#include "tools/loop/paper_controller.h"
#include "tools/loop/scenario.h"

// The parser's steady state must make no allocation.
#include "tools/common/allocation_counter.h"

namespace naowalk::agent {
namespace {

using testing::LoadRobot;
using testing::LoadTranscript;
using testing::ServerMessages;

// SimSpark prints 2 decimals: a value read back differs from the true one by at most half a unit.
constexpr double kHalfDecimal = 0.005;
// The world rounds the centre of pressure in the ankle-roll frame, the server in the foot body's
// frame; their origins differ by 0.035 m in z, so the two grids are half a unit apart there.
constexpr double kCopGridZ = kHalfDecimal + 1e-9;
// Sums of values that were each read from 2 decimals.
constexpr double kExactSum = 1e-9;

double Deg(double rad) { return rad * 180.0 / M_PI; }

Perception ParseOrFail(PerceptionParser& parser, const std::string& message) {
  Perception p;
  EXPECT_TRUE(parser.Parse(message, p)) << parser.error();
  return p;
}

TEST(AgentPerception, EveryRecordedServerMessageParses) {
  const struct {
    const char* file;
    int type;
  } cases[] = {{"transcript_type0_gt.txt", 0}, {"transcript_type0_stock.txt", 0}, {"transcript_type4_stock.txt", 4}};
  for (const auto& c : cases) {
    const auto robot = LoadRobot(c.type);
    PerceptionParser parser(robot.joints, robot.has_toes);
    Perception p;
    int parsed = 0, with_pose = 0;
    double previous_now = -1.0;
    for (const std::string& m : ServerMessages(LoadTranscript(c.file))) {
      ASSERT_TRUE(parser.Parse(m, p)) << c.file << " message " << parsed << ": " << parser.error();
      EXPECT_NEAR(p.now_s - previous_now, previous_now < 0 ? p.now_s + 1.0 : 0.02, 1e-6) << c.file << " " << parsed;
      previous_now = p.now_s;
      with_pose += p.has_pose ? 1 : 0;
      ++parsed;
    }
    EXPECT_GT(parsed, 30) << c.file;
    // Only the ground-truth scene sends the robot's pose, in every message.
    EXPECT_EQ(with_pose, std::string(c.file).find("_gt") != std::string::npos ? parsed : 0) << c.file;
  }
}

TEST(AgentPerception, ReadsTheValuesOfARecordedMessage) {
  const auto robot = LoadRobot(0);
  PerceptionParser parser(robot.joints, robot.has_toes);
  const auto messages = ServerMessages(LoadTranscript("transcript_type0_gt.txt"));
  const Perception p = ParseOrFail(parser, messages[102]);
  // S 102 as recorded: "(time (now 4.28))", "(ACC (n torso) (a 0.00 0.00 9.81))",
  // "(FRP (n rf) (c 0.00 -0.01 -0.01) (f 0.00 0.00 22.59))", torso See "(mypos -10.00 0.00 0.38)
  // (myorien -0.00)", head See "(mypos -10.00 0.00 0.54)".
  EXPECT_DOUBLE_EQ(p.now_s, 4.28);
  EXPECT_EQ(p.acc_mps2, Eigen::Vector3d(0.0, 0.0, 9.81));
  EXPECT_TRUE(p.frp[kFrpRightFoot].present);
  EXPECT_EQ(p.frp[kFrpRightFoot].c_m, Eigen::Vector3d(0.0, -0.01, -0.01));
  EXPECT_EQ(p.frp[kFrpRightFoot].f_n, Eigen::Vector3d(0.0, 0.0, 22.59));
  EXPECT_FALSE(p.frp[kFrpLeftToe].present);
  ASSERT_TRUE(p.has_pose);
  EXPECT_TRUE(p.pose_on_torso);  // the torso's See (right after ACC), not the head's
  EXPECT_EQ(p.mypos_m, Eigen::Vector3d(-10.0, 0.0, 0.38));

  SensorConversion conversion(*robot.model, robot.joints);
  sim::SensorReadings s;
  conversion.Convert(p, 0.0, s);
  // Foot frame: centre (c.y, -c.x, c.z) + the foot body's centre (0.03, 0, -0.035) from the URDF.
  EXPECT_EQ(conversion.foot_body_centre(0), Eigen::Vector3d(0.03, 0.0, -0.035));
  EXPECT_NEAR(s.feet[1].cop_F.x(), 0.02, kExactSum);
  EXPECT_NEAR(s.feet[1].cop_F.z(), -0.045, kExactSum);
  EXPECT_EQ(s.feet[1].force_F, Eigen::Vector3d(0.0, 0.0, 22.59));
  EXPECT_EQ(s.accel_T, Eigen::Vector3d(0.0, 0.0, 9.81));
}

// naowalk's world standing in SimSpark's zero pose, `steps` cycles after the beam.
sim::SensorReadings WorldStanding(const testing::RobotFixture& robot, int steps) {
  sim::World world(robot.model, sim::WorldConfig{});
  sim::BeamPose beam;
  beam.x_m = -10.0;
  world.Beam(beam);
  const std::vector<double> zero(robot.model->actuated_joints.size(), 0.0);
  for (int k = 0; k < steps; ++k) {
    world.SetJointVelocityCommands(zero);
    world.Step();
  }
  return world.sensors();
}

TEST(AgentPerception, RecordedStandingEqualsTheWorldStandingType0) {
  const auto robot = LoadRobot(0);
  PerceptionParser parser(robot.joints, robot.has_toes);
  SensorConversion conversion(*robot.model, robot.joints);
  // S 102: the last of 100 zero-velocity cycles after the beam (transcript header).
  const Perception p = ParseOrFail(parser, ServerMessages(LoadTranscript("transcript_type0_gt.txt"))[102]);
  sim::SensorReadings server;
  conversion.Convert(p, 0.0, server);
  const sim::SensorReadings world = WorldStanding(robot, 100);
  // The measured agreement of standing forces is 0.01 N per foot (tests/data/simspark/README).
  constexpr double kForceN = 0.02;
  double server_sum = 0.0, world_sum = 0.0;
  for (int side = 0; side < 2; ++side) {
    const sim::FootSensor &a = server.feet[side], &b = world.feet[side];
    EXPECT_TRUE(a.in_contact && b.in_contact) << side;
    EXPECT_NEAR(a.force_F.z(), b.force_F.z(), kForceN) << side;
    EXPECT_NEAR(a.force_F.x(), b.force_F.x(), kForceN) << side;
    EXPECT_NEAR(a.force_F.y(), b.force_F.y(), kForceN) << side;
    // The centre at rest: same sole, same 1 cm grid (one grid step of settling allowed).
    EXPECT_NEAR(a.cop_F.x(), b.cop_F.x(), 0.01 + kCopGridZ) << side;
    EXPECT_NEAR(a.cop_F.y(), b.cop_F.y(), 0.01 + kCopGridZ) << side;
    EXPECT_NEAR(a.cop_F.z(), b.cop_F.z(), kCopGridZ) << side;
    server_sum += a.force_F.z();
    world_sum += b.force_F.z();
  }
  EXPECT_NEAR(server_sum, 45.18, 0.01);  // 22.59 + 22.59 as recorded
  EXPECT_NEAR(world_sum, server_sum, 2 * kForceN);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(server.accel_T[k], world.accel_T[k], 2 * kHalfDecimal) << k;
    EXPECT_NEAR(Deg(server.gyro_T[k]), Deg(world.gyro_T[k]), 2 * kHalfDecimal) << k;
  }
  EXPECT_NEAR(server.accel_T.z(), 9.81, kHalfDecimal);
  // Joint angles: the commanded zero pose, in both, to the rounding.
  for (size_t i = 0; i < server.joint_angle_rad.size(); ++i) {
    EXPECT_NEAR(Deg(server.joint_angle_rad[i]), 0.0, 2 * kHalfDecimal) << robot.joints[i].name;
    EXPECT_NEAR(Deg(server.joint_angle_rad[i]), Deg(world.joint_angle_rad[i]), 2 * kHalfDecimal)
        << robot.joints[i].name;
  }
}

TEST(AgentPerception, RecordedStandingEqualsTheWorldStandingType4WithToes) {
  const auto robot = LoadRobot(4);
  ASSERT_TRUE(robot.has_toes);
  PerceptionParser parser(robot.joints, robot.has_toes);
  SensorConversion conversion(*robot.model, robot.joints);
  // S 32: 30 zero cycles after the beam; the sole and the toe both carry load.
  const Perception p = ParseOrFail(parser, ServerMessages(LoadTranscript("transcript_type4_stock.txt"))[32]);
  ASSERT_TRUE(p.frp[kFrpLeftFoot].present && p.frp[kFrpLeftToe].present);
  sim::SensorReadings server;
  conversion.Convert(p, 0.0, server);
  const sim::SensorReadings world = WorldStanding(robot, 100);
  for (int side = 0; side < 2; ++side) {
    // The toe's force belongs to its foot, as the world sums every contact of foot and toe.
    const double recorded = p.frp[side].f_n.z() + p.frp[side + 2].f_n.z();
    EXPECT_NEAR(server.feet[side].force_F.z(), recorded, kExactSum) << side;
    EXPECT_NEAR(server.feet[side].force_F.z(), world.feet[side].force_F.z(), 0.05) << side;
    EXPECT_NEAR(server.feet[side].cop_F.x(), world.feet[side].cop_F.x(), 0.01 + kCopGridZ) << side;
    // Both sides rounded to 2 decimals in different frames: the world once in the ankle-roll
    // frame, the server per body (the toe's centre, 5 mm below its body centre, reads -0.01).
    EXPECT_NEAR(server.feet[side].cop_F.z(), world.feet[side].cop_F.z(), 2 * kHalfDecimal + 1e-9) << side;
  }
}

TEST(AgentPerception, ToeForceAndCentreGoIntoTheFootFrame) {
  const auto robot = LoadRobot(4);
  const sim::RobotModel& model = *robot.model;
  PerceptionParser parser(robot.joints, robot.has_toes);
  SensorConversion conversion(model, robot.joints);
  const int toe_joint = model.FindActuated("LToePitch");
  ASSERT_GE(toe_joint, 0);
  // The toe bent down by 30 deg (llj7 = -30 in SimSpark's sign), 10 N on the toe only.
  std::string m = "(time (now 1.00))(GYR (n torso) (rt 0.00 0.00 0.00))(ACC (n torso) (a 0.00 0.00 9.81))";
  for (const AgentJoint& j : robot.joints)
    m += "(HJ (n " + j.perceptor + ") (ax " + (j.perceptor == "llj7" ? "-30.00" : "0.00") + "))";
  m += "(FRP (n lf1) (c 0.01 0.02 -0.01) (f 0.00 0.00 10.00))";
  const Perception p = ParseOrFail(parser, m);
  sim::SensorReadings s;
  conversion.Convert(p, 0.0, s);
  // Expected by forward kinematics of the whole model, not by the converter's own joint path.
  std::vector<double> q(model.actuated_joints.size(), 0.0);
  q[static_cast<size_t>(toe_joint)] = 30.0 * M_PI / 180.0;
  const auto T = model.LinkPosesInRoot(q);
  const int foot = model.FindLink("lfoot"), toe = model.FindLink("ltoe");
  const Eigen::Isometry3d T_FT = T[foot].inverse() * T[toe];
  const Eigen::Vector3d c_toe = Eigen::Vector3d(0.02, -0.01, -0.01) + model.links[toe].p_LC;
  const Eigen::Vector3d f_expected = T_FT.linear() * Eigen::Vector3d(0, 0, 10.0);
  ASSERT_TRUE(s.feet[0].in_contact);
  EXPECT_FALSE(s.feet[1].in_contact);
  EXPECT_TRUE((s.feet[0].cop_F - T_FT * c_toe).norm() < 1e-12) << s.feet[0].cop_F.transpose();
  EXPECT_TRUE((s.feet[0].force_F - f_expected).cwiseAbs().maxCoeff() <= kHalfDecimal) << s.feet[0].force_F.transpose();
  EXPECT_GT(std::abs(s.feet[0].force_F.x()), 4.0);  // 10 N sin 30: the rotation is applied

  // Sole and toe together: the forces add, the centre is the magnitude-weighted mean.
  std::string both = m + "(FRP (n lf) (c 0.00 0.00 -0.01) (f 0.00 0.00 30.00))";
  sim::SensorReadings s2;
  conversion.Convert(ParseOrFail(parser, both), 0.0, s2);
  const Eigen::Vector3d c_sole = Eigen::Vector3d(0.0, 0.0, -0.01) + conversion.foot_body_centre(0);
  const Eigen::Vector3d mean = (30.0 * c_sole + 10.0 * (T_FT * c_toe)) / 40.0;
  EXPECT_TRUE((s2.feet[0].cop_F - mean).norm() < 1e-9) << s2.feet[0].cop_F.transpose();
  EXPECT_NEAR(s2.feet[0].force_F.z(), 30.0 + f_expected.z(), kHalfDecimal);
}

// naowalk's own forward walk, every tick written as a server message and read back: the
// controller's input is the same, value for value.
TEST(AgentPerception, WorldWalkWrittenAsMessagesReadsBackToTheWorldsReadings) {
  const auto robot = LoadRobot(0);
  const std::string root = NAOWALK_SOURCE_DIR;
  const loop::Scenario scenario = loop::LoadScenario(root + "/configs/scenarios/forward.yaml");
  const walk::WalkParams params = loop::LoadWalkParams(root + "/configs/walk_forward.yaml");
  loop::PaperWalkController controller(*robot.model, params);
  loop::ClosedLoop closed_loop(robot.model, sim::WorldConfig{});
  struct Tick {
    sim::SensorReadings sensors;
    sim::GroundTruth truth;
  };
  std::vector<Tick> ticks;
  loop::RunOptions options;
  options.seconds = 4.0;
  options.on_tick = [&](const loop::TickView& v) { ticks.push_back({v.sensors, v.truth}); };
  closed_loop.Run(loop::ResolveParamsSteps(scenario, params), controller, options);
  ASSERT_GT(ticks.size(), 100u);

  PerceptionParser parser(robot.joints, robot.has_toes);
  SensorConversion conversion(*robot.model, robot.joints);
  const std::array<Eigen::Vector3d, 2> centres{conversion.foot_body_centre(0), conversion.foot_body_centre(1)};
  conversion.ResetRates(ticks[0].sensors.joint_angle_rad);
  Perception p;
  sim::SensorReadings back;
  int contacts = 0, single_support = 0;
  for (size_t k = 1; k < ticks.size(); ++k) {
    const sim::SensorReadings& w = ticks[k].sensors;
    const std::string m = testing::WritePerception(robot.joints, centres, w, 10.0 + w.time_s, &ticks[k].truth);
    ASSERT_TRUE(parser.Parse(m, p)) << "tick " << k << ": " << parser.error();
    conversion.Convert(p, w.time_s, back);
    for (size_t i = 0; i < w.joint_angle_rad.size(); ++i) {
      ASSERT_EQ(back.joint_angle_rad[i], w.joint_angle_rad[i]) << "tick " << k << " " << robot.joints[i].name;
      ASSERT_EQ(back.joint_rate_radps[i], w.joint_rate_radps[i]) << "tick " << k << " " << robot.joints[i].name;
    }
    ASSERT_EQ(back.gyro_T, w.gyro_T) << "tick " << k;
    ASSERT_EQ(back.accel_T, w.accel_T) << "tick " << k;
    for (int side = 0; side < 2; ++side) {
      const sim::FootSensor &a = back.feet[side], &b = w.feet[side];
      ASSERT_EQ(a.in_contact, b.in_contact) << "tick " << k << " foot " << side;
      contacts += b.in_contact ? 1 : 0;
      if (!b.in_contact) continue;
      ASSERT_EQ(a.force_F, b.force_F) << "tick " << k << " foot " << side;
      ASSERT_NEAR(a.cop_F.x(), b.cop_F.x(), kExactSum) << "tick " << k;
      ASSERT_NEAR(a.cop_F.y(), b.cop_F.y(), kExactSum) << "tick " << k;
      ASSERT_NEAR(a.cop_F.z(), b.cop_F.z(), kCopGridZ) << "tick " << k;
    }
    single_support += w.feet[0].in_contact != w.feet[1].in_contact ? 1 : 0;
    ASSERT_TRUE(p.has_pose && p.pose_on_torso);
    ASSERT_NEAR((p.mypos_m - ticks[k].truth.T_WT.translation()).cwiseAbs().maxCoeff(), 0.0, kHalfDecimal + 1e-12);
  }
  EXPECT_GT(single_support, 20);  // the walk stepped: feet lifted and landed
  EXPECT_GT(contacts, 100);
}

struct BadMessage {
  const char* text;
  const char* error;  // a part of the one-line error
};

TEST(AgentPerception, RejectsMalformedMessagesNamingTheElement) {
  const auto robot = LoadRobot(0);
  PerceptionParser parser(robot.joints, robot.has_toes);
  const std::string good = ServerMessages(LoadTranscript("transcript_type0_stock.txt"))[50];
  Perception p;
  ASSERT_TRUE(parser.Parse(good, p)) << parser.error();
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string m = good;
    const size_t at = m.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? m : m.replace(at, from.size(), to);
  };
  const size_t hj1 = good.find("(HJ (n hj1)");
  const std::string hj1_element = good.substr(hj1, good.find(')', good.find("(ax", hj1)) + 2 - hj1);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {good.substr(0, good.size() - 3), "expected \")\" to close the list"},
      {good + ")", "stray \")\""},
      {"", "an empty message"},
      {"time (now 1.00)", "expected \"(\" at the top level"},
      {replaced("(time (now ", "(time (now abc"), "time: expected (now X) with finite numbers"},
      {replaced("(time (now ", "(time (now nan"), "time: expected (now X) with finite numbers"},
      {replaced(hj1_element, "(HJ (n hj1) (ax 1e999))"), "HJ hj1: expected (ax X) with finite numbers"},
      {replaced(hj1_element, "(HJ (n hj1) (ax 1 2))"), "HJ hj1: expected (ax X) with finite numbers"},
      {replaced(hj1_element, "(HJ (n hj9) (ax 0.00))"), "HJ hj9: expected a hinge perceptor of this robot type"},
      {replaced(hj1_element, ""), "expected (HJ (n hj1) (ax X)) for HeadYaw"},
      {replaced(hj1_element, hj1_element + hj1_element), "one HJ hj1 per message"},
      {replaced("(GYR (n torso) (rt ", "(GYR (n torso) (rt 1.00 "), "GYR torso: expected (rt X Y Z)"},
      {replaced("(GYR (n torso)", "(GYR"), "GYR: expected"},
      {replaced("(ACC", "(ACX"), "expected (ACC (n torso) (a X Y Z))"},
      {good + "(FRP (n lf1) (c 0 0 0) (f 0 0 0))", "FRP lf1: expected lf or rf (this robot type has no toes)"},
      {replaced("(FRP (n lf) (c ", "(FRP (n lf) (q "), "FRP lf: expected (c X Y Z) with finite numbers"},
      {good + "(FRP (n rf) (c 0 0 0))", "FRP rf: "},
      {good + "(See (mypos 1 2))", "See mypos: expected (mypos X Y Z)"},
      {good + "(x ((((((((((((((((((()))))))))))))))))))", "lists nested at most"},
      {good + "(say \x01)", "control byte \\x01"},
      {good + "((GS))", "message: expected a list that starts with a name"},
  };
  for (const auto& [message, error] : cases) {
    EXPECT_FALSE(parser.Parse(message, p)) << message;
    EXPECT_NE(parser.error().find(error), std::string::npos) << "got: " << parser.error() << "\nwanted: " << error;
    EXPECT_EQ(parser.error().find('\n'), std::string::npos) << parser.error();
  }
  // And the same parser still reads a good message afterwards.
  EXPECT_TRUE(parser.Parse(good, p)) << parser.error();
}

TEST(AgentPerception, ParsingAndConvertingAllocateNothingOnceWarm) {
  const auto robot = LoadRobot(0);
  PerceptionParser parser(robot.joints, robot.has_toes);
  SensorConversion conversion(*robot.model, robot.joints);
  const auto messages = ServerMessages(LoadTranscript("transcript_type0_gt.txt"));
  Perception p;
  sim::SensorReadings s;
  for (int pass = 0; pass < 2; ++pass) {
    g_allocations = 0;
    g_counting = pass == 1;
    for (const std::string& m : messages) {
      if (!parser.Parse(m, p)) break;
      conversion.Convert(p, 0.0, s);
    }
    g_counting = false;
  }
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(s.feet[0].force_F.z() + s.feet[1].force_F.z(), 0.0);  // the loop did run to the end
}

// The side comes from the game state, (GS ... (team left|right)), read by the parser: a team
// named "right" in a See, (P (team right) ...), says nothing about the agent's side (issue 33,
// item 8).
TEST(AgentPerception, ReadsTheTeamsSideFromTheGameState) {
  const auto robot = LoadRobot(0);
  PerceptionParser parser(robot.joints, robot.has_toes);
  const auto messages = ServerMessages(LoadTranscript("transcript_type0_gt.txt"));
  const std::string& named = messages[2];  // the only one with (GS (unum 1) (team left) ...)
  ASSERT_NE(named.find("(team left)"), std::string::npos);
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string m = named;
    return m.replace(m.find(from), from.size(), to);
  };
  Perception p;
  ASSERT_TRUE(parser.Parse(named, p)) << parser.error();
  EXPECT_EQ(p.side, TeamSide::kLeft);
  ASSERT_TRUE(parser.Parse(messages[1], p)) << parser.error();
  EXPECT_EQ(p.side, TeamSide::kUnknown);
  ASSERT_TRUE(parser.Parse(replaced("(team left)", "(team right)"), p)) << parser.error();
  EXPECT_EQ(p.side, TeamSide::kRight);
  ASSERT_TRUE(parser.Parse(replaced("(P (team naowalk)", "(P (team right)"), p)) << parser.error();
  EXPECT_EQ(p.side, TeamSide::kLeft);
  EXPECT_FALSE(parser.Parse(replaced("(team left)", "(team middle)"), p));
  EXPECT_NE(parser.error().find("GS team: expected (team left) or (team right), found \"(team middle)"),
            std::string::npos)
      << parser.error();
  EXPECT_STREQ(TrainerTeamName(TeamSide::kRight), "Right");
  EXPECT_STREQ(TrainerTeamName(TeamSide::kUnknown), "Left");
}

TEST(AgentEffectors, SendsEveryEffectorFiniteWithinItsLimitInSimSparksSign) {
  const auto robot = LoadRobot(0);
  EffectorWriter writer(robot.joints);
  std::vector<double> v(robot.joints.size(), 0.5);
  const int knee = robot.model->FindActuated("LKneePitch");  // sign -1: lle4 = -v
  const int head = robot.model->FindActuated("HeadYaw");     // sign +1
  const int hip = robot.model->FindActuated("RHipRoll");
  v[static_cast<size_t>(knee)] = 1.25;
  v[static_cast<size_t>(head)] = std::nan("");
  v[static_cast<size_t>(hip)] = -1e9;
  const std::string m(writer.Write(v));
  EXPECT_TRUE(testing::CheckEffectorReply(m, robot.joints).empty()) << m;
  EXPECT_NE(m.find("(lle4 -1.25)"), std::string::npos) << m;
  EXPECT_NE(m.find("(he1 0)"), std::string::npos) << m;
  EXPECT_NE(m.find("(rle2 -6.13950014)"), std::string::npos) << m;
  EXPECT_EQ(m.rfind("(syn)"), m.size() - 5);
  EXPECT_EQ(writer.sent_radps()[static_cast<size_t>(hip)], -6.1395);

  // The checker the replay server applies does catch broken replies.
  EXPECT_FALSE(testing::CheckEffectorReply("(he1 nan)(syn)", robot.joints).empty());
  EXPECT_FALSE(testing::CheckEffectorReply(m.substr(0, m.size() - 5), robot.joints).empty());
  EXPECT_FALSE(testing::CheckEffectorReply("(nosuchjoint 1.0)" + m, robot.joints).empty());
  EXPECT_FALSE(testing::CheckEffectorReply("(he1 7.0)" + m.substr(m.find(")") + 1), robot.joints).empty());
}

// The settle sends a trainer move every cycle: the same text as TrainerMoveMessage, written
// into one buffer without allocating once warm.
TEST(AgentEffectors, TrainerMovesAreWrittenWithoutAllocating) {
  TrainerMoveWriter writer;
  EXPECT_EQ(std::string(writer.Write(1, TeamSide::kLeft, -10, 0, 0.4, 0)),
            TrainerMoveMessage(1, "Left", -10, 0, 0.4, 0));
  EXPECT_EQ(std::string(writer.Write(3, TeamSide::kRight, 1.5, -2.25, 0.35, 45)),
            "(agent (unum 3) (team Right) (move 1.5000 -2.2500 0.3500 -45.0000))");
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 100; ++k) writer.Write(1, TeamSide::kLeft, -1e6 * k, 1e6, 1e6, -1e6);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

TEST(AgentEffectors, HandshakeMessagesHaveTheRecordedShape) {
  EXPECT_EQ(SceneMessage("rsg/agent/nao/nao_hetero.rsg", 0), "(scene rsg/agent/nao/nao_hetero.rsg 0)");
  EXPECT_EQ(InitMessage(1, "naowalk"), "(init (unum 1)(teamname naowalk))(syn)");
  EXPECT_EQ(BeamMessage(-10, 0, 0), "(beam -10.0000 0.0000 0.0000)(syn)");
  EXPECT_TRUE(IsValidTeamName("naowalk_2-b"));
  EXPECT_FALSE(IsValidTeamName("two words"));
  EXPECT_FALSE(IsValidTeamName("a)b"));
  EXPECT_FALSE(IsValidTeamName(""));
}

}  // namespace
}  // namespace naowalk::agent
