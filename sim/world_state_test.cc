// World::SaveState / RestoreState: a restored world, the same or a fresh one, repeats the saved
// world's future bit for bit (poses, velocities, sensor readings, noise), through walking-like
// servo motion, pushes, ODE's sleeping robot and its waking, in both timings; states of other
// models or configurations are refused.
#include "sim/world.h"
#include "sim/world_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

namespace naowalk::sim {
namespace {

using testing::Nao;

WorldConfig Noisy(Timing timing = Timing::kSimSpark) {
  WorldConfig config;
  config.timing = timing;
  config.sensors.noise = {0.002, 0.01, 0.01, 0.05, 0.5};
  return config;
}

// Every body's trajectory so far (the world's hash) and every sensor reading of this tick.
uint64_t TickHash(const World& world) {
  const uint64_t h = testing::SensorHash(world.trajectory_hash(), world.sensors());
  return HashBits(HashBits(h, world.time_s()), world.fallen());
}

// An agent that swings its legs, arms and head (targets through its servo), stops sending
// anything for a while (the robot falls asleep), and gets pushed: its commands depend on
// the tick and on what it perceives. Copyable, like the world's state.
struct Agent {
  explicit Agent(const RobotModel& model) : model(&model), servo(model) {
    hold.assign(model.actuated_joints.size(), 0.0);
    hold[model.FindActuated("LShoulderPitch")] = M_PI / 2;
    hold[model.FindActuated("RShoulderPitch")] = M_PI / 2;
  }
  void Tick(World& world, int k) {
    std::vector<double> q = hold;
    const double phase = 0.15 * k;
    q[model->FindActuated("LHipPitch")] = -0.3 + 0.2 * std::sin(phase);
    q[model->FindActuated("LKneePitch")] = 0.6 - 0.2 * std::sin(phase);
    q[model->FindActuated("RHipPitch")] = -0.3 - 0.2 * std::sin(phase);
    q[model->FindActuated("RKneePitch")] = 0.6 + 0.2 * std::sin(phase);
    q[model->FindActuated("HeadYaw")] = 0.5 * std::sin(0.05 * k);
    const bool asleep = k % 200 >= 100 && k % 200 < 160;
    if (asleep) {
      std::fill(velocity.begin(), velocity.end(), 0.0);
      servo.Reset();
      world.SetJointTargets(world.sensors().joint_angle_rad);
    } else {
      servo.Compute(world.sensors().joint_angle_rad, q, velocity);
      world.SetJointTargets(q);
    }
    world.SetJointVelocityCommands(velocity);
    if (k % 200 == 170) world.ApplyTorsoForce(Eigen::Vector3d(25, -10, 0));
    if (k % 97 == 40) world.ApplyTorsoForce(Eigen::Vector3d(-15, 20, 5));
    world.Step();
  }
  const RobotModel* model;
  testing::HoldServo servo;
  std::vector<double> hold, velocity;
};

std::vector<uint64_t> RunTicks(World& world, Agent& agent, int from, int ticks) {
  std::vector<uint64_t> hashes;
  for (int k = from; k < from + ticks; ++k) {
    agent.Tick(world, k);
    hashes.push_back(TickHash(world));
  }
  return hashes;
}

// Saving a restored world gives the saved state back, bit for bit.
void ExpectSameBodies(const WorldState& a, const WorldState& b) {
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (size_t i = 0; i < a.bodies.size(); ++i) {
    const BodyState &x = a.bodies[i], &y = b.bodies[i];
    EXPECT_EQ(0, std::memcmp(x.q_WB.data(), y.q_WB.data(), sizeof(x.q_WB))) << "body " << i;
    EXPECT_EQ(0, std::memcmp(x.R_WB.data(), y.R_WB.data(), sizeof(x.R_WB))) << "body " << i;
    EXPECT_EQ(0, std::memcmp(x.p_W.data(), y.p_W.data(), sizeof(x.p_W))) << "body " << i;
    EXPECT_EQ(x.enabled, y.enabled) << "body " << i;
    EXPECT_EQ(x.auto_disable_steps_left, y.auto_disable_steps_left) << "body " << i;
  }
  EXPECT_EQ(a.geom_order, b.geom_order);
}

TEST(WorldStateTest, RestoredWorldsRepeatTheFutureBitForBit) {
  for (const Timing timing : {Timing::kSimSpark, Timing::kIdeal}) {
    SCOPED_TRACE(ToString(timing));
    constexpr int kBefore = 230;  // saved while asleep, after a push and two swings
    constexpr int kAfter = 150;   // through the waking push at 370
    World world(Nao(), Noisy(timing), 42);
    Agent agent(world.model());
    RunTicks(world, agent, 0, kBefore);
    const WorldState saved = world.SaveState();
    const Agent saved_agent = agent;
    const std::vector<uint64_t> original = RunTicks(world, agent, kBefore, kAfter);

    world.RestoreState(saved);
    ExpectSameBodies(world.SaveState(), saved);
    Agent again = saved_agent;
    EXPECT_EQ(RunTicks(world, again, kBefore, kAfter), original) << "same world";

    World fresh(Nao(), Noisy(timing), 7);  // another noise seed: the state brings its own stream
    const WorldState copy = saved;         // a copy restores as well
    fresh.RestoreState(copy);
    ExpectSameBodies(fresh.SaveState(), saved);
    Agent forked = saved_agent;
    EXPECT_EQ(RunTicks(fresh, forked, kBefore, kAfter), original) << "fresh world";
  }
}

TEST(WorldStateTest, ManySaveRestoreCyclesBetweenWorldsEqualTheStraightRun) {
  constexpr int kTicks = 420;
  World straight(Nao(), Noisy(), 5);
  Agent straight_agent(straight.model());
  const std::vector<uint64_t> expected = RunTicks(straight, straight_agent, 0, kTicks);
  EXPECT_TRUE(straight.fallen());  // the swinging legs topple it: the fall repeats as well

  // Each tick the state moves to the other world, which steps on: a different ODE world every
  // step, and once in a while the same world restoring its own state.
  World a(Nao(), Noisy(), 5), b(Nao(), Noisy(), 6);
  Agent agent(a.model());
  World* current = &a;
  for (int k = 0; k < kTicks; ++k) {
    World* next = k % 5 == 4 ? current : (current == &a ? &b : &a);
    const WorldState state = current->SaveState();
    next->RestoreState(state);
    if (k % 50 == 0) ExpectSameBodies(next->SaveState(), state);
    agent.Tick(*next, k);
    ASSERT_EQ(TickHash(*next), expected[k]) << "tick " << k;
    current = next;
  }
}

TEST(WorldStateTest, AStateSavedRightAfterABeamRestores) {
  // Before a beamed body's first step ODE's rotation matrix is the beam's, not its quaternion's.
  World world(Nao(), Noisy(), 3);
  BeamPose beam;
  beam.yaw_rad = 0.4;
  beam.torso_z_m = 0.42;
  beam.joint_angle_rad = Agent(world.model()).hold;
  world.Beam(beam);
  const WorldState saved = world.SaveState();
  Agent agent(world.model());
  const std::vector<uint64_t> original = RunTicks(world, agent, 0, 80);
  World fresh(Nao(), Noisy(), 3);
  fresh.RestoreState(saved);
  ExpectSameBodies(fresh.SaveState(), saved);
  Agent again(fresh.model());
  EXPECT_EQ(RunTicks(fresh, again, 0, 80), original);
}

TEST(WorldStateTest, RefusesStatesOfAnotherModelOrConfiguration) {
  World type0(Nao(0), WorldConfig{}), type3(Nao(3), WorldConfig{});
  try {
    type3.RestoreState(type0.SaveState());
    ADD_FAILURE() << "a type 0 state restored into a type 3 world";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("nao_type0.urdf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nao_type3.urdf"), std::string::npos) << e.what();
  }
  WorldConfig draggy;
  draggy.physics.linear_drag = 0.02;
  World other(Nao(0), draggy);
  try {
    other.RestoreState(type0.SaveState());
    ADD_FAILURE() << "a state of another configuration restored";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("physics.linear_drag: 0.01 in the state"), std::string::npos) << e.what();
  }
  // Another world of an equal model (loaded again) and an equal configuration is fine.
  World same(std::make_shared<const RobotModel>(*Nao(0)), WorldConfig{});
  EXPECT_NO_THROW(same.RestoreState(type0.SaveState()));
  WorldState broken = type0.SaveState();
  broken.bodies.pop_back();
  EXPECT_THROW(same.RestoreState(broken), std::invalid_argument);
  EXPECT_THROW(same.RestoreState(WorldState{}), std::invalid_argument);
}

TEST(WorldStateTest, AWorldKilledByAnOdeErrorRefusesToBeRestored) {
  const std::string path =
      std::string(NAOWALK_SOURCE_DIR) + "/tests/fuzz/regressions/fuzz_urdf/ode_failure_in_threaded_step.urdf";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  World world(std::make_shared<const RobotModel>(ParseRobotModel(xml, path)), WorldConfig{});
  const WorldState before = world.SaveState();
  StepStatus status = StepStatus::kOk;
  for (int k = 0; k < 5 && status == StepStatus::kOk; ++k) status = world.Step();
  ASSERT_EQ(status, StepStatus::kOdeError);
  EXPECT_THROW(world.RestoreState(before), std::runtime_error);
}

}  // namespace
}  // namespace naowalk::sim
