// The simulated Nao standing, servoing, dropping, and repeating itself bit for bit.
#include "sim/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <thread>

namespace naowalk::sim {
namespace {

constexpr double kWeight = 4.6071 * 9.81;  // 45.196 N

std::shared_ptr<const RobotModel> Nao(int type = 0) {
  static std::shared_ptr<const RobotModel> models[5];
  if (!models[type])
    models[type] = std::make_shared<const RobotModel>(LoadRobotModel(
        std::string(NAOWALK_SOURCE_DIR) + "/models/nao_type" + std::to_string(type) + ".urdf"));
  return models[type];
}

std::vector<double> ArmsDown(const RobotModel& m) {
  std::vector<double> q(m.actuated_joints.size(), 0.0);
  q[m.FindActuated("LShoulderPitch")] = M_PI / 2;
  q[m.FindActuated("RShoulderPitch")] = M_PI / 2;
  return q;
}

uint64_t StandAndHash(World& world, int steps) {
  BeamPose beam;
  beam.joint_angle_rad = ArmsDown(world.model());
  world.Beam(beam);
  world.SetJointTargets(beam.joint_angle_rad);
  for (int k = 0; k < steps; ++k) world.Step();
  return world.trajectory_hash();
}

TEST(WorldTest, StandsTenSecondsCarryingItsWeight) {
  WorldConfig config;
  config.sensors.quantize_like_simspark = false;  // SimSpark rounds the COP to 1 cm
  World world(Nao(), config);
  StandAndHash(world, 500);
  EXPECT_FALSE(world.fallen());
  const auto& feet = world.sensors().feet;
  EXPECT_TRUE(feet[0].in_contact && feet[1].in_contact);
  const double sum = feet[0].force_W.z() + feet[1].force_W.z();
  EXPECT_NEAR(sum, kWeight, 0.02 * kWeight);
  // The two feet share the load, and the foot-frame force reads the same total.
  EXPECT_NEAR(feet[0].force_F.z() + feet[1].force_F.z(), sum, 0.1);
  EXPECT_NEAR(world.ground_truth().T_WT.translation().z(), 0.385, 0.005);
  // Standing still: the accelerometer reads +g up, the gyro nothing.
  EXPECT_NEAR(world.sensors().accel_T.z(), 9.81, 0.05);
  EXPECT_NEAR(world.sensors().gyro_T.norm(), 0.0, 0.01);
  // Centres of pressure lie under the foot boxes (0.16 x 0.08, centre 0.03 ahead of the link).
  for (const auto& f : feet) {
    EXPECT_NEAR(f.cop_F.z(), -0.045, 0.002);
    EXPECT_LT(std::abs(f.cop_F.x() - 0.03), 0.08);
    EXPECT_LT(std::abs(f.cop_F.y()), 0.04);
  }
}

TEST(WorldTest, ServoReachesTargetWithinSpeedLimit) {
  WorldConfig config;
  config.sensors.quantize_like_simspark = false;
  World world(Nao(), config);
  StandAndHash(world, 25);
  const RobotModel& m = world.model();
  std::vector<double> q = ArmsDown(m);
  const int elbow = m.FindActuated("LElbowYaw");
  q[elbow] = 1.0;  // a 1 rad step on a free arm joint
  world.SetJointTargets(q);
  double max_rate = 0.0;
  for (int k = 0; k < 100; ++k) {
    world.Step();
    for (double rate : world.sensors().joint_rate_radps) max_rate = std::max(max_rate, std::abs(rate));
  }
  EXPECT_NEAR(world.sensors().joint_angle_rad[elbow], 1.0, 1e-3);
  // ODE's motor honours dParamVel up to the stop/constraint error; allow 0.5% slack.
  EXPECT_LE(max_rate, 6.1395 * 1.005);
  EXPECT_GT(max_rate, 3.0);  // the step was fast, so the clamp mattered
}

TEST(WorldTest, RawVelocityModeMovesAtTheCommandedRate) {
  WorldConfig config;
  config.servo.mode = ServoMode::kVelocity;
  config.sensors.quantize_like_simspark = false;
  World world(Nao(), config);
  const int head = world.model().FindActuated("HeadYaw");
  std::vector<double> v(world.model().actuated_joints.size(), 0.0);
  v[head] = 0.5;
  world.SetJointVelocityCommands(v);
  for (int k = 0; k < 50; ++k) world.Step();
  EXPECT_NEAR(world.sensors().joint_angle_rad[head], 0.5, 0.02);  // 0.5 rad/s for 1 s
}

TEST(WorldTest, DropFromTenCentimetresSettles) {
  World world(Nao(), WorldConfig{});
  BeamPose beam;
  beam.joint_angle_rad = ArmsDown(world.model());
  beam.torso_z_m = 0.385 + 0.1;
  world.Beam(beam);
  world.SetJointTargets(beam.joint_angle_rad);
  StepStatus status = StepStatus::kOk;
  double max_speed = 0.0;
  for (int k = 0; k < 150; ++k) {
    status = world.Step();
    max_speed = std::max(max_speed, world.ground_truth().v_WT.norm());
  }
  EXPECT_TRUE(status == StepStatus::kOk || status == StepStatus::kFell) << ToString(status);
  EXPECT_FALSE(world.dead());
  EXPECT_LT(max_speed, 3.0);  // free fall from 0.1 m reaches 1.4 m/s; no explosion
  EXPECT_LT(world.ground_truth().v_WT.norm(), 0.05);  // settled after 3 s
  EXPECT_GT(world.ground_truth().T_WT.translation().z(), 0.0);
}

TEST(WorldTest, QuickStepOptionFailsSafely) {
  WorldConfig config;
  config.physics.stepper = Stepper::kQuickStep;
  World world(Nao(), config);
  StandAndHash(world, 500);
  // QuickStep diverges on this model within about 10 steps (sim_benchmark); the divergence
  // must come back as a status while the process carries on.
  EXPECT_TRUE(world.dead() || world.fallen());
  EXPECT_NE(world.Step(), StepStatus::kOk);
}

TEST(WorldTest, HugeImpulseIsAStatusNotACrash) {
  World world(Nao(), WorldConfig{});
  StandAndHash(world, 10);
  world.ApplyTorsoForce(Eigen::Vector3d(1e12, 0, 0));
  StepStatus status = world.Step();
  for (int k = 0; k < 20 && status != StepStatus::kNonFinite && status != StepStatus::kOdeError; ++k)
    status = world.Step();
  EXPECT_TRUE(status == StepStatus::kNonFinite || status == StepStatus::kFell || status == StepStatus::kOdeError)
      << ToString(status);
}

// A model whose first step fails an ODE assertion inside a threaded job (found by fuzz_urdf):
// the step reports kOdeError, the world stays dead, and destroying it does not terminate the
// process (ODE's threading object cannot be freed after such a failure; see ~World).
TEST(WorldTest, OdeErrorInsideAStepIsAStatusAndTheWorldDestroysCleanly) {
  const std::string path =
      std::string(NAOWALK_SOURCE_DIR) + "/tests/fuzz/regressions/fuzz_urdf/ode_failure_in_threaded_step.urdf";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto model = std::make_shared<const RobotModel>(ParseRobotModel(xml, path));
  for (int round = 0; round < 3; ++round) {  // repeated: nothing left behind breaks the next world
    World world(model, WorldConfig{});
    StepStatus status = StepStatus::kOk;
    for (int k = 0; k < 5 && status == StepStatus::kOk; ++k) status = world.Step();
    EXPECT_EQ(status, StepStatus::kOdeError) << ToString(status);
    EXPECT_TRUE(world.dead());
    EXPECT_NE(world.Step(), StepStatus::kOk);
  }
  World healthy(Nao(), WorldConfig{});  // a normal world still works afterwards
  EXPECT_EQ(healthy.Step(), StepStatus::kOk);
}

TEST(WorldTest, NonFiniteTargetsAreRejected) {
  World world(Nao(), WorldConfig{});
  std::vector<double> q = ArmsDown(world.model());
  world.SetJointTargets(q);
  q[0] = std::nan("");
  world.SetJointTargets(q);
  EXPECT_EQ(world.Step(), StepStatus::kBadCommand);
  EXPECT_FALSE(world.dead());
}

TEST(WorldTest, FallIsDetected) {
  World world(Nao(), WorldConfig{});
  BeamPose beam;
  beam.joint_angle_rad = ArmsDown(world.model());
  world.Beam(beam);
  world.SetJointTargets(beam.joint_angle_rad);
  world.ApplyTorsoForce(Eigen::Vector3d(400, 0, 0));  // an 8 N s shove forward
  for (int k = 0; k < 250; ++k) world.Step();
  EXPECT_TRUE(world.fallen());
}

TEST(WorldDeterminismTest, SameRunTwiceAndAfterBeamGivesSameHash) {
  World a(Nao(), WorldConfig{}), b(Nao(), WorldConfig{});
  const uint64_t ha = StandAndHash(a, 200);
  EXPECT_EQ(ha, StandAndHash(b, 200));
  EXPECT_EQ(ha, StandAndHash(a, 200));  // a world reused after Beam() repeats itself
  World c(Nao(), WorldConfig{});
  EXPECT_NE(ha, StandAndHash(c, 199));  // and the hash does see a difference
}

TEST(WorldDeterminismTest, ThreadsGiveTheSequentialResults) {
  constexpr int kWorlds = 4;
  WorldConfig noisy;
  noisy.sensors.noise.joint_angle_rad = 0.001;
  auto run = [&](int i) {
    World w(Nao(i % 2 ? 0 : 3), noisy, 100 + static_cast<uint64_t>(i));
    return StandAndHash(w, 150);
  };
  std::vector<uint64_t> sequential(kWorlds), threaded(kWorlds);
  for (int i = 0; i < kWorlds; ++i) sequential[i] = run(i);
  std::vector<std::thread> threads;
  for (int i = 0; i < kWorlds; ++i) threads.emplace_back([&, i] { threaded[i] = run(i); });
  for (auto& t : threads) t.join();
  EXPECT_EQ(sequential, threaded);
}

TEST(WorldTest, EveryRobotTypeStands) {
  for (int type = 0; type <= 4; ++type) {
    SCOPED_TRACE(type);
    World world(Nao(type), WorldConfig{});
    StandAndHash(world, 250);
    EXPECT_FALSE(world.fallen());
    const auto& feet = world.sensors().feet;
    EXPECT_NEAR(feet[0].force_W.z() + feet[1].force_W.z(), kWeight, 0.02 * kWeight);
  }
}

}  // namespace
}  // namespace naowalk::sim
