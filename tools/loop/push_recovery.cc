// The largest impulse on the torso that a walk survives, from the front, back, left and right:
// the push-recovery scenario (walk forward at 0.5 m/s, push at 4 s over 0.1 s, survive = no
// fall in the 3 s after it), each impulse tried on every noise seed (configs/noise_ga.yaml),
// bisected to 0.01 N s. The push is along the field axes; the robot starts facing +x and its
// heading at 4 s stays within the beam-noise yaw (10 deg) and a few degrees of drift.
//
//   push_recovery [PARAMS.yaml=configs/walk_forward.yaml] [SEEDS=10] [FIRST_SEED=3001]
//   prints one markdown row per direction: survived impulse (N s), first failing impulse
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "tools/loop/closed_loop.h"
#include "tools/loop/noise_file.h"
#include "tools/loop/paper_controller.h"

namespace {

using namespace naowalk;
const std::string kRoot = NAOWALK_SOURCE_DIR;
constexpr double kPushAt_s = 4.0, kPushDuration_s = 0.1;
constexpr double kLargestTried_Ns = 6.0, kResolution_Ns = 0.01;

struct Trial {
  loop::ClosedLoop& closed_loop;
  loop::Controller& controller;
  const loop::Scenario& base;  // its "params" steps resolved
  uint64_t first_seed;
  int seeds;

  // True when the walk stays up on every seed after `impulse_ns` along `direction`.
  bool Survives(const Eigen::Vector3d& direction, double impulse_ns) const {
    loop::Scenario scenario = base;
    if (impulse_ns > 0)
      scenario.pushes.push_back({kPushAt_s, direction * (impulse_ns / kPushDuration_s), kPushDuration_s});
    for (int s = 0; s < seeds; ++s) {
      loop::RunOptions options;
      options.seed = first_seed + static_cast<uint64_t>(s);
      if (closed_loop.Run(scenario, controller, options).fell) return false;
    }
    return true;
  }
};

}  // namespace

int main(int argc, char** argv) {
  const std::string params_path = argc > 1 ? argv[1] : kRoot + "/configs/walk_forward.yaml";
  const int seeds = argc > 2 ? std::atoi(argv[2]) : 10;
  const uint64_t first_seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 3001;
  try {
    const walk::WalkParams params = loop::LoadWalkParams(params_path);
    loop::Scenario scenario = loop::LoadScenario(kRoot + "/configs/scenarios/push-recovery.yaml");
    sim::WorldConfig world;
    loop::ApplyNoise(loop::LoadNoiseConfig(kRoot + "/configs/noise_ga.yaml"), world, scenario);
    auto model = std::make_shared<const sim::RobotModel>(
        sim::LoadRobotModel(kRoot + "/models/nao_type" + std::to_string(params.robot_type) + ".urdf"));
    loop::ClosedLoop closed_loop(model, world);
    loop::PaperWalkController controller(*model, params);
    const loop::Scenario resolved = loop::ResolveParamsSteps(scenario, params);
    const Trial trial{closed_loop, controller, resolved, first_seed, seeds};
    std::printf("params: %s, %d seeds from %llu, timing %s\n", params_path.c_str(), seeds,
                static_cast<unsigned long long>(first_seed), sim::ToString(world.timing));
    if (!trial.Survives(Eigen::Vector3d::Zero(), 0.0)) {
      std::fprintf(stderr, "push_recovery: the walk falls without a push on one of the seeds\n");
      return 1;
    }
    std::printf("| Push from | Survived (N s) | Fell at (N s) |\n|---|---|---|\n");
    const struct {
      const char* name;
      Eigen::Vector3d direction;
    } pushes[] = {{"front", {-1, 0, 0}}, {"back", {1, 0, 0}}, {"left", {0, -1, 0}}, {"right", {0, 1, 0}}};
    for (const auto& push : pushes) {
      double survived = 0.0, fell = kLargestTried_Ns;
      if (trial.Survives(push.direction, fell)) {
        std::printf("| %s | >= %.2f | - |\n", push.name, fell);
        continue;
      }
      while (fell - survived > kResolution_Ns) {
        const double mid = 0.5 * (survived + fell);
        (trial.Survives(push.direction, mid) ? survived : fell) = mid;
      }
      std::printf("| %s | %.3f | %.3f |\n", push.name, survived, fell);
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "push_recovery: %s\n", e.what());
    return 1;
  }
  return 0;
}
