// Resident memory per world, measured in one process: the Nao model is loaded and one walk run
// first (libraries, ODE's per-thread data and lazy allocations are then paid for), then N more
// worlds, each with its own paper controller, walk the forward scenario for its full 10 s and
// are kept alive. The RSS growth divided by N is the memory one more world costs: what each
// GA worker adds, since a worker owns exactly one ClosedLoop and builds controllers in it.
//
//   loop_memory [N=8]   prints rss_before_mb, rss_after_mb, per_world_mb
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "tools/loop/closed_loop.h"
#include "tools/loop/paper_controller.h"

namespace {

const std::string kRoot = NAOWALK_SOURCE_DIR;

double ResidentMegabytes() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") {
      double kb = 0;
      status >> kb;
      return kb / 1024.0;
    }
    status.ignore(1 << 12, '\n');
  }
  return -1.0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace naowalk;
  const int n = argc > 1 ? std::atoi(argv[1]) : 8;
  if (n < 1 || n > 1000) {
    std::fprintf(stderr, "loop_memory: expected a world count in [1, 1000], got \"%s\"\n", argv[1]);
    return 2;
  }
  const auto model = std::make_shared<const sim::RobotModel>(sim::LoadRobotModel(kRoot + "/models/nao_type0.urdf"));
  const walk::WalkParams params = loop::LoadWalkParams(kRoot + "/configs/walk_forward_ga.yaml");
  const loop::Scenario scenario =
      loop::ResolveParamsSteps(loop::LoadScenario(kRoot + "/configs/scenarios/forward.yaml"), params);
  loop::RunOptions options;

  struct Worker {
    std::unique_ptr<loop::ClosedLoop> loop;
    std::unique_ptr<loop::PaperWalkController> controller;
  };
  auto add_worker = [&](std::vector<Worker>& workers) {
    Worker w{std::make_unique<loop::ClosedLoop>(model, sim::WorldConfig{}),
             std::make_unique<loop::PaperWalkController>(*model, params)};
    const loop::RunSummary s = w.loop->Run(scenario, *w.controller, options);
    if (s.fell) std::fprintf(stderr, "loop_memory: note: a run fell\n");
    workers.push_back(std::move(w));
  };
  std::vector<Worker> warm_up, workers;
  add_worker(warm_up);
  workers.reserve(static_cast<size_t>(n));
  const double before = ResidentMegabytes();
  for (int i = 0; i < n; ++i) add_worker(workers);
  const double after = ResidentMegabytes();
  std::printf("worlds: %d\nrss_before_mb: %.2f\nrss_after_mb: %.2f\nper_world_mb: %.3f\n", n, before, after,
              (after - before) / n);
  return 0;
}
