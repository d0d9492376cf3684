// Closed-loop cost against the physics alone, in one run: a 0.02 s tick of the paper's engine
// driving the Nao (sensors, engine, IK, servos, step) against collision + dWorldStep only.
#include <benchmark/benchmark.h>

#include "tools/loop/closed_loop.h"
#include "tools/loop/paper_controller.h"

namespace naowalk::loop {
namespace {

const std::string kRoot = NAOWALK_SOURCE_DIR;

std::shared_ptr<const sim::RobotModel> Nao() {
  static auto model = std::make_shared<const sim::RobotModel>(sim::LoadRobotModel(kRoot + "/models/nao_type0.urdf"));
  return model;
}

// Whole 10 s forward runs; items = ticks, so items_per_second is closed-loop ticks per second.
void BM_ClosedLoopForward10s(benchmark::State& state) {
  const walk::WalkParams params = LoadWalkParams(kRoot + "/configs/walk_forward.yaml");
  const Scenario scenario = ResolveParamsSteps(LoadScenario(kRoot + "/configs/scenarios/forward.yaml"), params);
  ClosedLoop loop(Nao(), sim::WorldConfig{});
  PaperWalkController controller(*Nao(), params);
  RunOptions options;
  long ticks = 0;
  for (auto _ : state) {
    const RunSummary s = loop.Run(scenario, controller, options);
    ticks += std::lround(s.sim_time_s / 0.02);
    benchmark::DoNotOptimize(s.trajectory_hash);
  }
  state.SetItemsProcessed(ticks);
  state.counters["realtime_factor"] =
      benchmark::Counter(static_cast<double>(ticks) * 0.02, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ClosedLoopForward10s)->Unit(benchmark::kMillisecond);

// The same number of physics-only steps (collision + dWorldStep) while the robot walks:
// the engine ticks outside the timed region so the contact configuration is a walking one.
void BM_PhysicsOnlyWhileWalking(benchmark::State& state) {
  const walk::WalkParams params = LoadWalkParams(kRoot + "/configs/walk_forward.yaml");
  sim::WorldConfig config;
  config.physics.auto_disable = false;
  sim::World world(Nao(), config);
  PaperWalkController controller(*Nao(), params);
  ServoStage servo(*Nao(), controller.servo());
  sim::BeamPose beam;
  beam.joint_angle_rad = controller.InitialPose();
  world.Beam(beam);
  ControllerOutput out;
  out.q_target = beam.joint_angle_rad;
  out.joint_velocity_radps.assign(out.q_target.size(), 0.0);
  const StepCommand command{true, params.step_x_m, 0, 0};
  long ticks = 0;
  for (auto _ : state) {
    state.PauseTiming();
    controller.Tick(world.sensors(), command, out);
    servo.Compute(world.sensors().joint_angle_rad, out, out.joint_velocity_radps);
    world.SetJointTargets(out.q_target);
    world.SetJointVelocityCommands(out.joint_velocity_radps);
    state.ResumeTiming();
    world.StepPhysicsOnly(true);
    ++ticks;
    state.PauseTiming();
    world.Step();  // keeps the sensors and the walk going (untimed)
    if (world.fallen() || world.time_s() > 9.5) {
      world.Beam(beam);
      controller.Reset();
      servo.Reset();
    }
    state.ResumeTiming();
  }
  state.SetItemsProcessed(ticks);
}
BENCHMARK(BM_PhysicsOnlyWhileWalking)->Unit(benchmark::kMicrosecond);

// The controller alone: sensors -> engine -> IK -> targets.
void BM_ControllerTick(benchmark::State& state) {
  const walk::WalkParams params = LoadWalkParams(kRoot + "/configs/walk_forward.yaml");
  sim::World world(Nao(), sim::WorldConfig{});
  PaperWalkController controller(*Nao(), params);
  ControllerOutput out;
  out.q_target = controller.InitialPose();
  out.joint_velocity_radps.assign(out.q_target.size(), 0.0);
  const StepCommand command{true, params.step_x_m, 0, 0};
  for (auto _ : state) controller.Tick(world.sensors(), command, out);
}
BENCHMARK(BM_ControllerTick)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace naowalk::loop

BENCHMARK_MAIN();
