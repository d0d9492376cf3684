// Microbenchmarks of the walk engine's per-tick work: a full WalkEngine::Tick while walking,
// one leg IK call, and one ZOH discretisation of the two-mass LIPM.

#include <benchmark/benchmark.h>

#include "walk/engine.h"
#include "walk/leg_kinematics.h"
#include "walk/lipm.h"

namespace naowalk::walk {
namespace {

void BM_EngineTickWalking(benchmark::State& state) {
  const WalkParams params;
  WalkEngine engine(params, LegGeometry::ForRobotType(0));
  EngineInput in;
  in.q_measured = engine.stand_pose();
  in.command = WalkCommand{true, 0.05, 0.01, 0.1};
  for (auto& f : in.feet) {
    f.in_contact = true;
    f.force_z_n = 20.0;
  }
  for (int k = 0; k < 100; ++k) in.q_measured = engine.Tick(in).q_target;  // reach walking
  for (auto _ : state) {
    const EngineOutput out = engine.Tick(in);
    in.q_measured = out.q_target;
    benchmark::DoNotOptimize(in.q_measured);
  }
}
BENCHMARK(BM_EngineTickWalking)->Unit(benchmark::kMicrosecond);

void BM_LegInverseKinematics(benchmark::State& state) {
  const LegGeometry g = LegGeometry::ForRobotType(0);
  const LegAngles q = {-0.1, 0.05, -0.5, 1.0, -0.5, -0.05};
  const Pose3 target = LegForwardKinematics(g, Foot::kLeft, q);
  for (auto _ : state) {
    LegIkResult r = LegInverseKinematics(g, Foot::kLeft, target);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_LegInverseKinematics)->Unit(benchmark::kMicrosecond);

// Worst case: an unreachable target makes the solver try all its seeds.
void BM_LegInverseKinematicsUnreachable(benchmark::State& state) {
  const LegGeometry g = LegGeometry::ForRobotType(0);
  Pose3 target;
  target.p = Eigen::Vector3d(0.1, 0.055, -0.45);
  for (auto _ : state) {
    LegIkResult r = LegInverseKinematics(g, Foot::kLeft, target);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_LegInverseKinematicsUnreachable)->Unit(benchmark::kMicrosecond);

void BM_DiscretizeZoh(benchmark::State& state) {
  const TwoMassModel m = TwoMassFromGeometry(LegGeometry::ForRobotType(0));
  double z = 0.24;
  for (auto _ : state) {
    LipmDiscrete d = DiscretizeZoh(MakeLipm(m, z, 0.1), kTickS);
    benchmark::DoNotOptimize(d);
    z += 1e-9;
  }
}
BENCHMARK(BM_DiscretizeZoh)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace naowalk::walk

BENCHMARK_MAIN();
