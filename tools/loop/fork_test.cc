// Forking a closed-loop walk mid-walk: the world's state (sim::World::SaveState) and a copy of
// the controller (PaperWalkController is a value type) continue in a fresh world exactly as
// the original run does, tick for tick, noise and all.
#include <gtest/gtest.h>

#include <type_traits>

#include "tools/loop/closed_loop.h"
#include "tools/loop/noise_file.h"
#include "tools/loop/paper_controller.h"
#include "tools/loop/scenario.h"

#include "tools/loop/loop_test_util.h"

namespace naowalk::loop {
namespace {

using testing::kConfigs;
using testing::Nao;

static_assert(std::is_copy_constructible_v<PaperWalkController>, "a fork copies the controller");
static_assert(std::is_copy_constructible_v<ServoStage>, "a fork copies the servo stage");

// One closed-loop tick as an Episode runs it (without pushes); the world's hash after it.
// `scenario`'s params steps are resolved.
uint64_t Tick(const Scenario& scenario, long k, sim::World& world, PaperWalkController& controller, ServoStage& servo,
              ControllerOutput& out) {
  const StepCommand command = scenario.CommandAt(static_cast<double>(k) * kControlPeriodS);
  controller.Tick(world.sensors(), command, out);
  servo.Compute(world.sensors().joint_angle_rad, out, out.joint_velocity_radps);
  world.SetJointTargets(out.q_target);
  world.SetJointVelocityCommands(out.joint_velocity_radps);
  world.Step();
  return world.trajectory_hash();
}

TEST(ForkTest, AForkedWalkRepeatsTheRestOfTheRunBitForBit) {
  const walk::WalkParams params = LoadWalkParams(kConfigs + "/walk_forward_ga.yaml");
  Scenario scenario = ResolveParamsSteps(LoadScenario(ScenarioPath(kConfigs, "forward")), params);
  sim::WorldConfig config;
  ApplyNoise(LoadNoiseConfig(kConfigs + "/noise_ga.yaml"), config, scenario);
  constexpr uint64_t kSeed = 11;
  constexpr long kForkTick = 150, kRestTicks = 200;  // fork 3 s into the walk, run 4 s more

  sim::World world(Nao(), config, kSeed);
  PaperWalkController controller(*Nao(), params);
  ServoStage servo(*Nao(), controller.servo());
  sim::BeamPose beam;
  beam.x_m = scenario.start_x_m;
  beam.y_m = scenario.start_y_m;
  beam.yaw_rad = scenario.start_yaw_rad;
  beam.joint_angle_rad = controller.InitialPose();
  world.Beam(beam);
  world.SetJointTargets(beam.joint_angle_rad);
  ControllerOutput out;
  out.q_target = beam.joint_angle_rad;
  out.joint_velocity_radps.assign(out.q_target.size(), 0.0);
  const double start_x = world.ground_truth().T_WT.translation().x();
  for (long k = 0; k < kForkTick; ++k) Tick(scenario, k, world, controller, servo, out);
  ASSERT_GT(world.ground_truth().T_WT.translation().x() - start_x, 0.3) << "not walking at the fork";

  // The fork: the world's state, the controller, the servo stage and the last output, copied.
  const sim::WorldState state = world.SaveState();
  PaperWalkController fork_controller = controller;
  ServoStage fork_servo = servo;
  ControllerOutput fork_out = out;

  std::vector<uint64_t> original;
  for (long k = kForkTick; k < kForkTick + kRestTicks; ++k)
    original.push_back(Tick(scenario, k, world, controller, servo, out));
  ASSERT_FALSE(world.fallen());

  sim::World fork_world(Nao(), config, kSeed + 1);
  fork_world.RestoreState(state);
  for (long k = kForkTick; k < kForkTick + kRestTicks; ++k)
    ASSERT_EQ(Tick(scenario, k, fork_world, fork_controller, fork_servo, fork_out), original[k - kForkTick])
        << "tick " << k;
  EXPECT_EQ(fork_world.ground_truth().T_WT.matrix(), world.ground_truth().T_WT.matrix());
}

}  // namespace
}  // namespace naowalk::loop

namespace naowalk::loop {
namespace {

// A ClosedLoop reused for the same seed must walk exactly what a fresh one walks with it: the
// world's sensor noise starts over, not where the previous run left it.
TEST(ClosedLoopReuse, TheSameSeedTwiceWalksWhatAFreshLoopWalks) {
  const walk::WalkParams params = LoadWalkParams(kConfigs + "/walk_forward_ga.yaml");
  Scenario scenario = ResolveParamsSteps(LoadScenario(ScenarioPath(kConfigs, "forward")), params);
  sim::WorldConfig config;
  ApplyNoise(LoadNoiseConfig(kConfigs + "/noise_ga.yaml"), config, scenario);
  RunOptions options;
  options.seed = 21;
  options.seconds = 2.0;
  PaperWalkController controller(*Nao(), params);
  const RunSummary fresh = ClosedLoop(Nao(), config).Run(scenario, controller, options);
  ClosedLoop reused(Nao(), config);
  const RunSummary first = reused.Run(scenario, controller, options);
  const RunSummary again = reused.Run(scenario, controller, options);
  EXPECT_EQ(first.trajectory_hash, fresh.trajectory_hash);
  EXPECT_EQ(again.trajectory_hash, fresh.trajectory_hash);
  EXPECT_EQ(again.distance_x_m, fresh.distance_x_m);
  // And after another seed in between.
  options.seed = 22;
  reused.Run(scenario, controller, options);
  options.seed = 21;
  EXPECT_EQ(reused.Run(scenario, controller, options).trajectory_hash, fresh.trajectory_hash);
}

}  // namespace
}  // namespace naowalk::loop
