#include "tools/loop/push_recovery.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <stdexcept>
#include <thread>
#include <vector>

#include "sim/format_double.h"
#include "tools/loop/closed_loop.h"
#include "tools/loop/noise_file.h"
#include "tools/loop/walk_params_file.h"

namespace naowalk::loop {

const char* ToString(PushSide side) {
  switch (side) {
    case PushSide::kFront: return "front";
    case PushSide::kBack: return "back";
    case PushSide::kLeft: return "left";
    case PushSide::kRight: return "right";
  }
  return "?";
}

Eigen::Vector3d PushDirection(PushSide side) {
  switch (side) {
    case PushSide::kFront: return {-1, 0, 0};
    case PushSide::kBack: return {1, 0, 0};
    case PushSide::kLeft: return {0, -1, 0};
    case PushSide::kRight: return {0, 1, 0};
  }
  return Eigen::Vector3d::Zero();
}

PushRecoverySetup LoadPushRecoverySetup(const std::string& configs_dir, const walk::WalkParams& params) {
  PushRecoverySetup setup;
  setup.scenario_path = configs_dir + "/scenarios/push-recovery.yaml";
  setup.noise_path = configs_dir + "/noise_ga.yaml";
  Scenario scenario = LoadScenario(setup.scenario_path);
  ApplyNoise(LoadNoiseConfig(setup.noise_path), setup.world, scenario);
  setup.scenario = ResolveParamsSteps(scenario, params);
  return setup;
}

namespace {

// One thread's robot: a world kept between runs and a controller of its own.
struct Worker {
  ClosedLoop closed_loop;
  std::unique_ptr<Controller> controller;
};

// The index of the first seed that falls walking `scenario`, or `seeds` if none does. Worker w
// runs the indices w, w + n, ... in order and stops at its first fall or at an index above the
// smallest fallen one found so far. The smallest fallen index is never skipped (every index
// found is at least it), so the answer does not depend on how the threads are scheduled.
int FirstFall(std::vector<Worker>& workers, const Scenario& scenario, int seeds, uint64_t first_seed) {
  const int n = static_cast<int>(workers.size());
  std::atomic<int> first_fall(seeds);
  std::vector<std::exception_ptr> errors(workers.size());
  auto work = [&](int w) {
    try {
      for (int s = w; s < seeds && s < first_fall.load(); s += n) {
        RunOptions options;
        options.seed = first_seed + static_cast<uint64_t>(s);
        if (workers[w].closed_loop.Run(scenario, *workers[w].controller, options).fell) {
          int current = first_fall.load();
          while (s < current && !first_fall.compare_exchange_weak(current, s)) {
          }
          return;
        }
      }
    } catch (...) {
      errors[w] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  for (int w = 1; w < n; ++w) threads.emplace_back(work, w);
  work(0);
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return first_fall.load();
}

void CheckOptions(const PushRecoveryOptions& o) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("push recovery: " + what); };
  if (o.seeds < 1) fail("seeds: expected at least 1, got " + std::to_string(o.seeds));
  if (o.threads < 1) fail("threads: expected at least 1, got " + std::to_string(o.threads));
  if (!(o.push_at_s >= 0)) fail("push_at_s: expected a time >= 0 s");
  if (!IsWholeTicks(o.push_duration_s))
    fail("push_duration_s: expected " + WholeTicksExpected() + ", got " + FormatDouble(o.push_duration_s));
  if (!(o.largest_ns > 0)) fail("largest_ns: expected an impulse > 0 N s");
  if (!(o.resolution_ns > 0)) fail("resolution_ns: expected an impulse > 0 N s");
}

}  // namespace

PushRecoveryTable MeasurePushRecovery(std::shared_ptr<const sim::RobotModel> model, const sim::WorldConfig& world,
                                      const Scenario& scenario, const ControllerMaker& make_controller,
                                      const PushRecoveryOptions& options, const PushTrialCallback& on_trial) {
  CheckOptions(options);
  std::vector<Worker> workers;
  const int n = std::min(options.threads, options.seeds);
  workers.reserve(static_cast<size_t>(n));
  for (int w = 0; w < n; ++w) {
    workers.push_back({ClosedLoop(model, world), make_controller()});
    if (!workers.back().controller) throw std::invalid_argument("push recovery: the controller maker made none");
  }

  PushRecoveryTable table;
  // One impulse from one side on every seed.
  auto survives = [&](PushSide side, double impulse_ns) {
    Scenario pushed = scenario;
    if (impulse_ns > 0)
      pushed.pushes.push_back(
          {options.push_at_s, PushDirection(side) * (impulse_ns / options.push_duration_s), options.push_duration_s});
    const int fall = FirstFall(workers, pushed, options.seeds, options.first_seed);
    PushTrial trial{side, impulse_ns, fall == options.seeds, 0};
    if (!trial.survived) trial.fallen_seed = options.first_seed + static_cast<uint64_t>(fall);
    ++table.trials;
    if (on_trial) on_trial(trial);
    return trial;
  };

  const PushTrial unpushed = survives(PushSide::kFront, 0.0);
  if (!unpushed.survived)
    throw std::runtime_error("the walk falls without a push on seed " + std::to_string(unpushed.fallen_seed));
  for (size_t i = 0; i < kPushSides.size(); ++i) {
    PushLimit& limit = table.limits[i];
    limit.side = kPushSides[i];
    if (survives(limit.side, options.largest_ns).survived) {
      limit.survived_ns = options.largest_ns;
      continue;
    }
    // Bisection: every seed survived limit.survived_ns, a seed fell at `fell`.
    double fell = options.largest_ns;
    while (fell - limit.survived_ns > options.resolution_ns) {
      const double mid = 0.5 * (limit.survived_ns + fell);
      (survives(limit.side, mid).survived ? limit.survived_ns : fell) = mid;
    }
    limit.fell_ns = fell;
  }
  return table;
}

}  // namespace naowalk::loop
