// The simulated Nao standing, servoing, dropping, and repeating itself bit for bit.
#include "sim/world.h"
#include "sim/world_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <thread>

namespace naowalk::sim {
namespace {

constexpr double kWeight = 4.6071 * 9.81;  // 45.196 N

using testing::Nao;
using testing::SensorHash;

std::vector<double> ArmsDown(const RobotModel& m) {
  std::vector<double> q(m.actuated_joints.size(), 0.0);
  q[m.FindActuated("LShoulderPitch")] = M_PI / 2;
  q[m.FindActuated("RShoulderPitch")] = M_PI / 2;
  return q;
}

// One cycle of a SimSpark agent holding `q`: its servo's velocities (or, in the ideal timing,
// the targets themselves) go to the world, which steps.
StepStatus StepHolding(World& world, testing::HoldServo& servo, const std::vector<double>& q) {
  std::vector<double> v;
  servo.Compute(world.sensors().joint_angle_rad, q, v);
  world.SetJointTargets(q);
  world.SetJointVelocityCommands(v);
  return world.Step();
}

uint64_t StandAndHash(World& world, int steps) {
  BeamPose beam;
  beam.joint_angle_rad = ArmsDown(world.model());
  world.Beam(beam);
  testing::HoldServo servo(world.model());
  for (int k = 0; k < steps; ++k) StepHolding(world, servo, beam.joint_angle_rad);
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

TEST(WorldTest, IdealServoReachesTargetWithinSpeedLimit) {
  WorldConfig config;
  config.timing = Timing::kIdeal;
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

TEST(WorldTest, VelocityCommandsMoveAtTheCommandedRate) {
  WorldConfig config;
  config.sensors.quantize_like_simspark = false;
  World world(Nao(), config);
  const int head = world.model().FindActuated("HeadYaw");
  std::vector<double> v(world.model().actuated_joints.size(), 0.0);
  v[head] = 0.5;
  world.SetJointVelocityCommands(v);
  for (int k = 0; k < 51; ++k) world.Step();                      // the first step still runs the command before
  EXPECT_NEAR(world.sensors().joint_angle_rad[head], 0.5, 0.02);  // 0.5 rad/s for 1 s
}

// SimSpark's latency (../shared/simspark/pulse_headyaw.csv): 2 rad/s on HeadYaw sent in reply
// to perception t moves nothing by perception t + 1 and 0.04 rad by t + 2. The ideal timing
// acts a cycle earlier.
TEST(WorldTest, ACommandFirstActsOneCycleAfterItIsSent) {
  for (const Timing timing : {Timing::kSimSpark, Timing::kIdeal}) {
    SCOPED_TRACE(ToString(timing));
    WorldConfig config;
    config.timing = timing;
    World world(Nao(), config);
    StandAndHash(world, 50);
    const int head = world.model().FindActuated("HeadYaw");
    const std::vector<double> hold = world.sensors().joint_angle_rad;
    const double q_t = hold[head];
    std::vector<double> pulse(hold.size(), 0.0), rest(hold.size(), 0.0);
    pulse[head] = 2.0;
    world.SetJointVelocityCommands(pulse);
    world.SetJointTargets(hold, pulse);  // the ideal servo: feed-forward 2 rad/s, no error
    world.Step();
    const double q_t1 = world.sensors().joint_angle_rad[head];
    world.SetJointVelocityCommands(rest);
    std::vector<double> moved = hold;
    moved[head] = q_t1;
    world.SetJointTargets(moved);
    world.Step();
    const double q_t2 = world.sensors().joint_angle_rad[head];
    if (timing == Timing::kSimSpark) {
      EXPECT_NEAR(q_t1 - q_t, 0.0, 2e-4);  // 2e-4 rad: about one rounding step of 0.01 deg
      EXPECT_NEAR(q_t2 - q_t, 0.04, 2e-4);
    } else {
      EXPECT_NEAR(q_t1 - q_t, 0.04, 2e-3);
    }
  }
}

// The accelerometer is one cycle older than the gyro in SimSpark timing: a world replaying
// the same commands in both timings reports in SimSpark's, after each step, the ideal world's
// reading of the step before.
TEST(WorldTest, AccelerometerIsOneCycleStaleInSimSparkTiming) {
  WorldConfig simspark_config, ideal_config;
  ideal_config.timing = Timing::kIdeal;
  ideal_config.servo.kp_per_s = 0.0;  // both worlds' motors then hold velocity 0: same motion
  World simspark(Nao(), simspark_config), ideal(Nao(), ideal_config);
  BeamPose beam;
  beam.joint_angle_rad = ArmsDown(simspark.model());
  beam.torso_z_m = 0.385 + 0.05;  // a drop, so the acceleration changes from step to step
  simspark.Beam(beam);
  ideal.Beam(beam);
  Eigen::Vector3d previous_ideal = ideal.sensors().accel_T;
  int differing = 0;
  for (int k = 0; k < 30; ++k) {
    simspark.Step();
    ideal.Step();
    ASSERT_EQ(simspark.trajectory_hash(), ideal.trajectory_hash()) << "step " << k;
    EXPECT_EQ(simspark.sensors().accel_T, previous_ideal) << "step " << k;
    EXPECT_EQ(simspark.sensors().gyro_T, ideal.sensors().gyro_T) << "step " << k;
    differing += (ideal.sensors().accel_T - previous_ideal).norm() > 0.05;
    previous_ideal = ideal.sensors().accel_T;
  }
  EXPECT_GT(differing, 3);  // the readings did change, so the shift was visible
}

TEST(WorldTest, DropFromTenCentimetresSettles) {
  World world(Nao(), WorldConfig{});
  BeamPose beam;
  beam.joint_angle_rad = ArmsDown(world.model());
  beam.torso_z_m = 0.385 + 0.1;
  world.Beam(beam);
  testing::HoldServo servo(world.model());
  StepStatus status = StepStatus::kOk;
  double max_speed = 0.0;
  for (int k = 0; k < 150; ++k) {
    status = StepHolding(world, servo, beam.joint_angle_rad);
    max_speed = std::max(max_speed, world.ground_truth().v_WT.norm());
  }
  EXPECT_TRUE(status == StepStatus::kOk || status == StepStatus::kFell) << ToString(status);
  EXPECT_FALSE(world.dead());
  EXPECT_LT(max_speed, 3.0);                          // free fall from 0.1 m reaches 1.4 m/s; no explosion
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

TEST(WorldTest, NonFiniteCommandsAreRejected) {
  World world(Nao(), WorldConfig{});
  std::vector<double> v(world.model().actuated_joints.size(), 0.0);
  world.SetJointVelocityCommands(v);
  EXPECT_EQ(world.Step(), StepStatus::kOk);
  v[0] = std::nan("");
  world.SetJointVelocityCommands(v);
  EXPECT_EQ(world.Step(), StepStatus::kBadCommand);
  EXPECT_FALSE(world.dead());

  WorldConfig ideal;
  ideal.timing = Timing::kIdeal;
  World ideal_world(Nao(), ideal);
  std::vector<double> q = ArmsDown(ideal_world.model());
  q[0] = std::nan("");
  ideal_world.SetJointTargets(q);
  EXPECT_EQ(ideal_world.Step(), StepStatus::kBadCommand);
  EXPECT_FALSE(ideal_world.dead());
}

// The links the sensors read must exist: a model without one is a ModelError naming the link,
// its configuration key and the model file, never a world that reads some other link.
TEST(WorldTest, AMissingTorsoOrFootLinkIsAModelError) {
  auto message = [](const WorldConfig& config) {
    try {
      World world(Nao(), config);
    } catch (const ModelError& e) {
      return std::string(e.what());
    }
    return std::string("no ModelError");
  };
  const std::string source = Nao()->source;
  WorldConfig no_torso;
  no_torso.sensors.torso_link = "chest";
  EXPECT_EQ(message(no_torso), source +
                                   ": expected a link \"chest\" (the world configuration's sensors.torso_link), "
                                   "got no link of that name");
  WorldConfig no_right_foot;
  no_right_foot.sensors.foot_links = {"lfoot", "rsole"};
  EXPECT_EQ(message(no_right_foot),
            source +
                ": expected a link \"rsole\" (the world configuration's sensors.foot_links[1]), "
                "got no link of that name");
  WorldConfig toes;  // any existing links will do: the toes of type 4 as the feet
  toes.sensors.foot_links = {"ltoe", "rtoe"};
  EXPECT_NO_THROW({ World world(Nao(4), toes); });
}

TEST(WorldTest, FallIsDetected) {
  World world(Nao(), WorldConfig{});
  BeamPose beam;
  beam.joint_angle_rad = ArmsDown(world.model());
  world.Beam(beam);
  testing::HoldServo servo(world.model());
  world.ApplyTorsoForce(Eigen::Vector3d(400, 0, 0));  // an 8 N s shove forward
  for (int k = 0; k < 250; ++k) StepHolding(world, servo, beam.joint_angle_rad);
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

// Four 400-tick runs recorded before the sensor model moved to sim/sensor_model.cc and
// SimSpark's auto-disable from ODE into world.cc: the robot swings its head, gets no commands
// (ODE's auto-disable puts it to sleep: the torso exactly still for the given ticks), is pushed
// awake and held again; noise in both timings, two substeps, the type 4 model. Each hash covers
// every sensor reading and the trajectory, tick by tick. Re-recorded once, on 2026-12-25, when
// the CoP's height moved onto SimSpark's grid about the foot body's centre (runs 0, 2 and 3,
// which put readings on the grid; the still ticks, and every golden trajectory, as before).
TEST(WorldDeterminismTest, SensorsAndSleepRepeatTheRunsRecordedBeforeTheSensorModelMoved) {
  const struct {
    uint64_t hash;
    int still_ticks;
  } recorded[4] = {{0x342f940e93c6acc3ull, 184},
                   {0x4f6755440741ff71ull, 0},
                   {0x7af3d2304987c3a6ull, 189},
                   {0x7a0e94a7fccf5c87ull, 194}};
  for (int c = 0; c < 4; ++c) {
    SCOPED_TRACE(c);
    WorldConfig config;
    uint64_t seed = 0;
    int type = 0;
    if (c == 0) {
      seed = 11;
      config.sensors.noise = {0.002, 0.01, 0.01, 0.05, 0.5};
    }
    if (c == 1) {
      seed = 5;
      config.timing = Timing::kIdeal;
      config.sensors.quantize_like_simspark = false;
      config.sensors.noise = {0.002, 0.01, 0.01, 0.05, 0.5};
    }
    if (c == 2) type = 4;
    if (c == 3) {
      config.physics.substeps = 2;
      seed = 3;
      config.sensors.noise.gyro_radps = 0.01;
    }
    World world(Nao(type), config, seed);
    const RobotModel& model = world.model();
    BeamPose beam;
    beam.joint_angle_rad = ArmsDown(model);
    beam.torso_z_m = c == 2 ? -1.0 : 0.385 + 0.02;
    world.Beam(beam);
    testing::HoldServo servo(model);
    std::vector<double> v, zero(model.actuated_joints.size(), 0.0);
    uint64_t h = SensorHash(0xcbf29ce484222325ull, world.sensors());
    int still = 0;
    for (int k = 0; k < 400; ++k) {
      std::vector<double> q = beam.joint_angle_rad;
      if (k < 100) q[model.FindActuated("HeadYaw")] = 0.3 * std::sin(0.1 * k);
      if (k >= 100 && k < 300) {
        world.SetJointVelocityCommands(zero);
        world.SetJointTargets(world.sensors().joint_angle_rad);
      } else {
        servo.Compute(world.sensors().joint_angle_rad, q, v);
        world.SetJointVelocityCommands(v);
        world.SetJointTargets(q);
      }
      if (k == 300) world.ApplyTorsoForce(Eigen::Vector3d(20, 0, 0));
      world.Step();
      h = SensorHash(HashBits(h, static_cast<double>(world.trajectory_hash())), world.sensors());
      still += world.ground_truth().v_WT.squaredNorm() == 0.0;
    }
    EXPECT_EQ(h, recorded[c].hash);
    EXPECT_EQ(still, recorded[c].still_ticks);
  }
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
