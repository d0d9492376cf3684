// Cost of one 0.02 s step of the standing Nao: ODE alone against naowalk's full step; the cost
// of saving and restoring the world's state.
#include <benchmark/benchmark.h>

#include <cmath>

#include "sim/world.h"
#include "sim/world_test_util.h"

namespace naowalk::sim {
namespace {

std::shared_ptr<const RobotModel> Nao() {
  static auto model =
      std::make_shared<const RobotModel>(LoadRobotModel(std::string(NAOWALK_SOURCE_DIR) + "/models/nao_type0.urdf"));
  return model;
}

std::unique_ptr<World> StandingWorld(const WorldConfig& config, int settle_steps = 50) {
  auto world = std::make_unique<World>(Nao(), config);
  BeamPose beam;
  beam.joint_angle_rad.assign(world->model().actuated_joints.size(), 0.0);
  beam.joint_angle_rad[world->model().FindActuated("LShoulderPitch")] = M_PI / 2;
  beam.joint_angle_rad[world->model().FindActuated("RShoulderPitch")] = M_PI / 2;
  world->Beam(beam);
  world->SetJointTargets(beam.joint_angle_rad);
  testing::HoldServo servo(world->model());
  std::vector<double> v;
  for (int k = 0; k < settle_steps; ++k) {  // settle on the ground, held by an agent's servo
    servo.Compute(world->sensors().joint_angle_rad, beam.joint_angle_rad, v);
    world->SetJointVelocityCommands(v);
    world->Step();
  }
  world->SetJointVelocityCommands(std::vector<double>(v.size(), 0.0));  // then motors hold still
  return world;
}

// dWorldStep with the same contact joints: the physics SimSpark itself pays for.
// Auto-disable is off in the baselines: without servo commands ODE would put the standing
// robot to sleep and step nothing.
WorldConfig AwakeConfig() {
  WorldConfig config;
  config.physics.auto_disable = false;
  return config;
}

void BM_PhysicsOnlyCollideAndWorldStep(benchmark::State& state) {
  auto world = StandingWorld(AwakeConfig());
  for (auto _ : state) world->StepPhysicsOnly(true);
}
BENCHMARK(BM_PhysicsOnlyCollideAndWorldStep)->Unit(benchmark::kMicrosecond);

// dWorldStep alone (the robot is in the air after the first step: fewer constraint rows).
void BM_BareWorldStepNoContacts(benchmark::State& state) {
  auto world = StandingWorld(AwakeConfig());
  for (auto _ : state) world->StepPhysicsOnly(false);
}
BENCHMARK(BM_BareWorldStepNoContacts)->Unit(benchmark::kMicrosecond);

// naowalk's full step: collision, servos, drag, dWorldStep, sensors, checks and hash.
void BM_FullStep(benchmark::State& state) {
  auto world = StandingWorld(WorldConfig{});
  for (auto _ : state) benchmark::DoNotOptimize(world->Step());
}
BENCHMARK(BM_FullStep)->Unit(benchmark::kMicrosecond);

void BM_FullStepAwake(benchmark::State& state) {
  auto world = StandingWorld(AwakeConfig());
  for (auto _ : state) benchmark::DoNotOptimize(world->Step());
}
BENCHMARK(BM_FullStepAwake)->Unit(benchmark::kMicrosecond);

// SaveState and RestoreState, to compare with one full step (BM_FullStepAwake). The states
// come from a robot swinging its arms, so that the orientations restored vary; restoring
// cycles through them.
std::vector<WorldState> SwingingStates(World& world, int count) {
  std::vector<WorldState> states;
  testing::HoldServo servo(world.model());
  std::vector<double> q(world.model().actuated_joints.size(), 0.0), v;
  for (int k = 0; k < count; ++k) {
    q[world.model().FindActuated("LShoulderPitch")] = 1.5 * std::sin(0.2 * k);
    q[world.model().FindActuated("RShoulderPitch")] = 1.5 * std::cos(0.2 * k);
    servo.Compute(world.sensors().joint_angle_rad, q, v);
    world.SetJointVelocityCommands(v);
    world.Step();
    states.push_back(world.SaveState());
  }
  return states;
}

void BM_SaveState(benchmark::State& state) {
  auto world = StandingWorld(AwakeConfig());
  for (auto _ : state) benchmark::DoNotOptimize(world->SaveState());
}
BENCHMARK(BM_SaveState)->Unit(benchmark::kMicrosecond);

void BM_RestoreState(benchmark::State& state) {
  auto world = StandingWorld(AwakeConfig());
  const std::vector<WorldState> states = SwingingStates(*world, 64);
  size_t i = 0;
  for (auto _ : state) world->RestoreState(states[i++ % states.size()]);
}
BENCHMARK(BM_RestoreState)->Unit(benchmark::kMicrosecond);

// A rollout fork's cost: restore, then one step.
void BM_RestoreStateAndStep(benchmark::State& state) {
  auto world = StandingWorld(AwakeConfig());
  const std::vector<WorldState> states = SwingingStates(*world, 64);
  size_t i = 0;
  for (auto _ : state) {
    world->RestoreState(states[i++ % states.size()]);
    benchmark::DoNotOptimize(world->Step());
  }
}
BENCHMARK(BM_RestoreStateAndStep)->Unit(benchmark::kMicrosecond);

// QuickStep (20 iterations) diverges on this model at 0.02 s; the world is re-beamed whenever
// it dies so that only live steps are timed. "deaths" counts the divergences.
void BM_FullStepQuickStep(benchmark::State& state) {
  WorldConfig config = AwakeConfig();
  config.physics.stepper = Stepper::kQuickStep;
  auto world = StandingWorld(config, 0);
  double deaths = 0, live_steps = 0;
  for (auto _ : state) {
    if (world->dead() || world->fallen()) {
      state.PauseTiming();
      world = StandingWorld(config, 0);
      deaths += 1;
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(world->Step());
    live_steps += 1;
  }
  state.counters["steps_per_death"] = deaths > 0 ? live_steps / deaths : live_steps;
}
BENCHMARK(BM_FullStepQuickStep)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace naowalk::sim

BENCHMARK_MAIN();
