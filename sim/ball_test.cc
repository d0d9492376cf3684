// SimSpark's ball in naowalk's world (WorldConfig::ball): its bounce, its roll, the robot's push,
// its part in the trajectory hash and in the saved state, and a world without it unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "sim/world.h"
#include "sim/world_test_util.h"
#include "tools/common/allocation_counter.h"

namespace naowalk::sim {
namespace {

using testing::Nao;

constexpr double kG = 9.81;

WorldConfig WithBall() {
  WorldConfig c;
  c.ball.enabled = true;
  return c;
}

// The robot standing 5 m from the ball's start, out of its way.
void RobotAway(World& world) {
  BeamPose beam;
  beam.x_m = -5.0;
  world.Beam(beam);
}

// How far the ball's centre rests below its radius: ODE's contact surface layer, where no ERP
// acts, plus the soft contact's spring under the ball's weight. A contact of ERP e and CFM c at
// step h is a spring of k = e / (h c) (ODE's manual, "Soft constraint and constraint force
// mixing"): m g / k = m g h c / e = 0.73 mm.
double RestingDepth(const WorldConfig& c) {
  const BallConfig& b = c.ball;
  return c.physics.contact_surface_layer_m + b.mass_kg * kG * c.physics.step_s * b.ground.soft_cfm / b.ground.soft_erp;
}

// The first rebound: ODE's bounce asks the contact for a normal speed of e v_in after it, but its
// soft CFM yields: the impulse reaches (1/m) / (1/m + cfm/h) of the asked change (1 + e) v_in, so
// the ball leaves at e' v_in with e' = 0.94 (1 + e) - 1 = 0.69 and rises (e' v_in)^2 / (2 g).
// The apex of a rigid contact, 0.8^2 x 0.5 m = 0.32 m, is not reached.
TEST(BallTest, ABallDroppedFromHalfAMetreReboundsAsItsSoftBounceAndComesToRest) {
  const WorldConfig config = WithBall();
  World world(Nao(), config);
  RobotAway(world);
  const BallConfig& ball = config.ball;
  const double r = ball.radius_m;
  constexpr double kDropM = 0.5;  // the ball's bottom above the ground
  world.SetBall(Eigen::Vector3d(0, 0, r + kDropM), Eigen::Vector3d::Zero());
  double apex = 0.0, impact_speed = 0.0;
  bool rising = false, rebounded = false;
  for (int k = 0; k < 500; ++k) {  // 10 s
    world.Step();
    const BallState b = world.ball();
    if (rebounded) continue;
    if (!rising) impact_speed = std::max(impact_speed, -b.v_W.z());
    if (b.v_W.z() > 0) rising = true;
    if (rising) apex = std::max(apex, b.p_W.z() - r);
    if (rising && b.v_W.z() <= 0) rebounded = true;
  }
  const double inverse_mass = 1.0 / ball.mass_kg;
  const double e_soft =
      (1 + ball.ground.bounce) * inverse_mass / (inverse_mass + ball.ground.soft_cfm / config.physics.step_s) - 1;
  const double soft_apex = std::pow(e_soft * impact_speed, 2) / (2 * kG);
  const BallState rest = world.ball();
  std::printf(
      "ball: dropped from %.2f m: impact %.4f m/s, first rebound apex %.4f m (soft bounce e' = %.4f: %.4f m; "
      "rigid 0.8^2 x %.2f = %.4f m); at rest z = %.6f m (radius %.3f m less %.6f m), %s\n",
      kDropM, impact_speed, apex, e_soft, soft_apex, kDropM, 0.64 * kDropM, rest.p_W.z(), r, RestingDepth(config),
      rest.enabled ? "awake" : "asleep");
  // The impact speed: sqrt(2 g h) less the drag's work and the last step before the contact.
  EXPECT_NEAR(impact_speed, std::sqrt(2 * kG * kDropM), 0.2);
  // Within 8 % of the soft bounce's apex: the drag on the way up takes 3 %, and the apex and the
  // impact speed are sampled once per 0.02 s step.
  EXPECT_NEAR(apex, soft_apex, 0.08 * soft_apex);
  EXPECT_LT(apex, 0.64 * kDropM);
  // At rest on the ground, asleep, sunk by the surface layer and the soft contact's spring
  // (1.73 mm in all, so not within 1 mm of z = radius): to 10 um, as auto-disable stops it once
  // slower than 0.01 m/s for 10 steps, a few um short of the spring's rest.
  EXPECT_FALSE(rest.enabled);
  EXPECT_NEAR(rest.p_W.z(), r - RestingDepth(config), 1e-5);
  EXPECT_EQ(rest.p_W.x(), 0.0);
  EXPECT_EQ(rest.p_W.y(), 0.0);
}

// A ball rolling on the ground: the ball starts sliding at v0 with no spin; the slip's tangential
// force (v_t / slip, about 3 N against the ball's 0.26 N weight) makes it roll within a step or
// two, at 5/7 v0 (a solid sphere's I = 2/5 m r^2; angular momentum about the contact point is
// kept). Rolling, the drags -k v and -k_w w slow it as exp(-lambda t) with lambda =
// (k + k_w / r^2) / (7/5 m): it goes (5/7 v0) / lambda in all, 0.68 m from 1 m/s.
TEST(BallTest, ABallRollingAtOneMetrePerSecondStopsWithinTheDragsDistance) {
  const WorldConfig config = WithBall();
  World world(Nao(), config);
  RobotAway(world);
  for (int k = 0; k < 50; ++k) world.Step();  // the ball settles into the ground
  const Eigen::Vector3d start = world.ball().p_W;
  constexpr double kV0 = 1.0;
  world.SetBall(start, Eigen::Vector3d(kV0, 0, 0));
  const BallConfig& b = config.ball;
  const double lambda = (b.linear_drag + b.angular_drag / (b.radius_m * b.radius_m)) / (1.4 * b.mass_kg);
  const double rolling_distance = (5.0 / 7.0) * kV0 / lambda;
  double speed_after_10_steps = 0.0;
  int steps_to_sleep = -1;
  for (int k = 0; k < 1000; ++k) {  // 20 s
    world.Step();
    if (k == 9) speed_after_10_steps = world.ball().v_W.norm();
    if (steps_to_sleep < 0 && !world.ball().enabled) steps_to_sleep = k + 1;
  }
  const BallState end = world.ball();
  const double distance = (end.p_W - start).norm();
  std::printf(
      "ball: rolling from %.1f m/s: %.4f m/s after 0.2 s (5/7 v0 exp(-lambda 0.2 s) = %.4f), "
      "distance %.4f m (rolling estimate %.4f m, lambda %.4f /s), asleep after %.2f s, y drift %.2e m\n",
      kV0, speed_after_10_steps, 5.0 / 7.0 * kV0 * std::exp(-lambda * 0.2), distance, rolling_distance, lambda,
      steps_to_sleep * 0.02, end.p_W.y() - start.y());
  // Rolling at 5/7 v0 after a few steps, not sliding at v0.
  EXPECT_NEAR(speed_after_10_steps, 5.0 / 7.0 * kV0 * std::exp(-lambda * 0.2), 0.03);
  // The distance within 2 % of the estimate: the first steps slide, and the ball sits 1.7 mm
  // deep (RestingDepth).
  EXPECT_NEAR(distance, rolling_distance, 0.02 * rolling_distance);
  EXPECT_LT(distance, kV0 * b.mass_kg / b.linear_drag);  // a sliding ball with only drag: 2.6 m
  EXPECT_FALSE(end.enabled) << "the ball sleeps once slower than ODE's thresholds";
  EXPECT_NEAR(end.p_W.y(), start.y(), 1e-9);
}

std::vector<double> ArmsDown(const RobotModel& m) {
  std::vector<double> q(m.actuated_joints.size(), 0.0);
  q[m.FindActuated("LShoulderPitch")] = M_PI / 2;
  q[m.FindActuated("RShoulderPitch")] = M_PI / 2;
  return q;
}

// The robot standing at x = 1 m, holding its pose; the ball at rest 1 mm in front of the right
// foot's toe (the foot box's top front edge, 2 cm up); after 0.2 s, with `kick`, the right hip
// pitch turns forward at 3 rad/s (the leg swings ahead) for 0.6 s.
struct PushRun {
  Eigen::Vector3d ball_start = Eigen::Vector3d::Zero();
  BallState ball;
  bool fallen = false;
  uint64_t hash = 0;
};

PushRun Push(bool kick, const WorldConfig& config = WithBall()) {
  World world(Nao(), config);
  BeamPose beam;
  beam.x_m = 1.0;
  beam.joint_angle_rad = ArmsDown(world.model());
  world.Beam(beam);
  testing::HoldServo servo(world.model());
  std::vector<double> v;
  auto step = [&](int hip, double hip_velocity) {
    servo.Compute(world.sensors().joint_angle_rad, beam.joint_angle_rad, v);
    if (hip >= 0) v[static_cast<size_t>(hip)] = hip_velocity;
    world.SetJointVelocityCommands(v);
    world.Step();
  };
  for (int k = 0; k < 25; ++k) step(-1, 0.0);
  const double r = config.ball.radius_m;
  constexpr double kToeEdgeM = 0.02;  // the foot box's height
  const Eigen::Vector3d toe = world.ground_truth().T_WF[1] * Eigen::Vector3d(0.11, 0.0, -0.045);
  PushRun run;
  run.ball_start =
      Eigen::Vector3d(toe.x() + std::sqrt(r * r - kToeEdgeM * kToeEdgeM) + 0.001, toe.y(), r - RestingDepth(config));
  world.SetBall(run.ball_start, Eigen::Vector3d::Zero());
  const int hip = world.model().FindActuated("RHipPitch");
  for (int k = 0; k < 40; ++k) step(kick && k >= 10 ? hip : -1, -3.0);
  run.ball = world.ball();
  run.fallen = world.fallen();
  run.hash = world.trajectory_hash();
  return run;
}

TEST(BallTest, TheRobotsLegPushesTheBall) {
  const PushRun still = Push(false), kick = Push(true);
  const Eigen::Vector3d moved = kick.ball.p_W - kick.ball_start;
  std::printf(
      "ball: in front of the right toe: moved %.2e m with the robot still, (%.4f, %.4f) m by the leg's "
      "swing, %.3f m/s\n",
      (still.ball.p_W - still.ball_start).norm(), moved.x(), moved.y(), kick.ball.v_W.norm());
  // Still, the ball rests where it was put (it touches nothing but the ground).
  EXPECT_LT((still.ball.p_W - still.ball_start).norm(), 1e-4);
  // The swing pushes it forward by centimetres; the robot stays up.
  EXPECT_GT(moved.x(), 0.02);
  EXPECT_LT(std::abs(moved.y()), 0.5 * moved.x());
  EXPECT_FALSE(kick.fallen);
}

// Two worlds, the same pushes: the same trajectory hash, which covers the ball.
TEST(BallTest, TwoWorldsPushingTheBallGiveTheSameHash) {
  const PushRun a = Push(true), b = Push(true);
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_EQ(std::memcmp(a.ball.p_W.data(), b.ball.p_W.data(), sizeof(double) * 3), 0);
  EXPECT_NE(a.hash, Push(false).hash);
}

// A state saved mid-roll, restored into another world, continues bit for bit: the ball's body,
// its sleep countdown and the robot's.
TEST(BallTest, ARollSavedAndRestoredContinuesBitForBit) {
  const WorldConfig config = WithBall();
  World a(Nao(), config), b(Nao(), config);
  RobotAway(a);
  a.SetBall(Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(1.0, 0.5, 0.0));
  for (int k = 0; k < 30; ++k) a.Step();
  const WorldState saved = a.SaveState();
  EXPECT_TRUE(saved.has_ball);
  for (int k = 0; k < 400; ++k) a.Step();  // past the ball's sleep
  b.RestoreState(saved);
  for (int k = 0; k < 400; ++k) b.Step();
  EXPECT_EQ(a.trajectory_hash(), b.trajectory_hash());
  const BallState ba = a.ball(), bb = b.ball();
  EXPECT_EQ(std::memcmp(ba.p_W.data(), bb.p_W.data(), sizeof(double) * 3), 0);
  EXPECT_EQ(ba.enabled, bb.enabled);
  // A state of a world without the ball is refused (another configuration).
  World no_ball(Nao(), WorldConfig{});
  EXPECT_THROW(no_ball.RestoreState(saved), ConfigError);
}

// ball.enabled false (the default): no ball, and the world is the world built without the ball's
// section, whatever its other keys say: the same hash, step for step.
TEST(BallTest, ADisabledBallLeavesTheWorldAsWithoutTheSection) {
  const WorldConfig none = WorldConfig{};
  const WorldConfig disabled =
      ParseWorldConfig("ball:\n  enabled: false\n  radius_m: 0.05\n  robot_contact:\n    bounce: 0.1\n", "off.yaml");
  EXPECT_FALSE(disabled.ball.enabled);
  World a(Nao(), none), b(Nao(), disabled);
  EXPECT_FALSE(b.has_ball());
  EXPECT_FALSE(b.SaveState().has_ball);
  EXPECT_EQ(b.ball().p_W, Eigen::Vector3d::Zero());
  EXPECT_THROW(b.SetBall(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), std::logic_error);
  BeamPose beam;
  beam.joint_angle_rad = ArmsDown(a.model());
  a.Beam(beam);
  b.Beam(beam);
  testing::HoldServo servo_a(a.model()), servo_b(b.model());
  std::vector<double> v;
  for (int k = 0; k < 200; ++k) {
    servo_a.Compute(a.sensors().joint_angle_rad, beam.joint_angle_rad, v);
    a.SetJointVelocityCommands(v);
    a.Step();
    servo_b.Compute(b.sensors().joint_angle_rad, beam.joint_angle_rad, v);
    b.SetJointVelocityCommands(v);
    b.Step();
    ASSERT_EQ(a.trajectory_hash(), b.trajectory_hash()) << "step " << k;
  }
  EXPECT_EQ(a.Snapshot().shapes.size(), b.Snapshot().shapes.size());
}

// The ball's island is solved apart from the robot's by dWorldStep: a ball that touches nothing
// but the ground leaves every robot body where a world without it puts them, bit for bit.
TEST(BallTest, ABallAwayFromTheRobotLeavesTheRobotsTrajectory) {
  World a(Nao(), WorldConfig{}), b(Nao(), WithBall());
  BeamPose beam;
  beam.x_m = -3.0;
  beam.joint_angle_rad = ArmsDown(a.model());
  a.Beam(beam);
  b.Beam(beam);
  b.SetBall(Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(0.5, 0.2, 0.0));  // bouncing and rolling
  testing::HoldServo servo_a(a.model()), servo_b(b.model());
  std::vector<double> target = beam.joint_angle_rad, v;
  uint64_t sensors_a = 0, sensors_b = 0;
  for (int k = 0; k < 300; ++k) {
    target[a.model().FindActuated("LKneePitch")] = target[a.model().FindActuated("RKneePitch")] =
        0.4 * std::sin(0.05 * k);  // a squat
    servo_a.Compute(a.sensors().joint_angle_rad, target, v);
    a.SetJointVelocityCommands(v);
    a.Step();
    servo_b.Compute(b.sensors().joint_angle_rad, target, v);
    b.SetJointVelocityCommands(v);
    b.Step();
    sensors_a = testing::SensorHash(sensors_a, a.sensors());
    sensors_b = testing::SensorHash(sensors_b, b.sensors());
  }
  EXPECT_EQ(sensors_a, sensors_b);
  for (size_t link = 0; link < a.model().links.size(); ++link)
    EXPECT_TRUE(a.link_pose(static_cast<int>(link)).matrix() == b.link_pose(static_cast<int>(link)).matrix())
        << a.model().links[link].name;
  EXPECT_NE(a.trajectory_hash(), b.trajectory_hash()) << "the hash covers the ball";
  EXPECT_EQ(b.Snapshot().shapes.size(), a.Snapshot().shapes.size() + 1) << "the ball is drawn";
}

// The tick with the ball, its contacts with the ground and the robot included, allocates nothing.
TEST(BallTest, StepWithTheBallAllocatesNothing) {
  World world(Nao(), WithBall());
  BeamPose beam;
  world.Beam(beam);
  world.SetBall(Eigen::Vector3d(0.15, -0.05, 0.3), Eigen::Vector3d(-0.5, 0, 0));  // onto the right foot
  std::vector<double> v(world.model().actuated_joints.size(), 0.0);
  for (int k = 0; k < 5; ++k) world.Step();
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 50; ++k) {
    world.SetJointVelocityCommands(v);
    world.Step();
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

}  // namespace
}  // namespace naowalk::sim
