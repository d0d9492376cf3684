// naowalk push: the push-recovery table (tools/loop/push_recovery.h), the largest impulse on
// the torso that a walk survives from the front, back, left and right, as a summary.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include "tools/cli/commands.h"
#include "tools/common/progress.h"
#include "tools/common/summary.h"
#include "tools/loop/push_recovery.h"
#include "tools/loop/walk_params_file.h"

namespace naowalk::cli {
namespace {

// {"survived_ns": x, "fell_ns": y}, y null when nothing up to the largest impulse fell (a NaN is
// written as null).
common::Summary LimitSummary(const loop::PushLimit& limit) {
  common::Summary s;
  s.Add("survived_ns", limit.survived_ns);
  s.Add("fell_ns", limit.fell_ns ? *limit.fell_ns : std::nan(""));
  return s;
}

}  // namespace

CommandLine PushCommandLine() {
  const loop::PushRecoveryOptions defaults;
  CommandLine c("push", "[options]",
                "Prints the push-recovery table: the largest impulse the walk survives from each side.");
  c.AddText("params", "F",
            "walk parameters YAML: a path, else a file name in configs/ (default configs/walk_forward.yaml, the "
            "hand-tuned set)");
  AddControllerOption(c);
  c.AddInteger("robot-type", "N", "SimSpark robot type 0..4 (default: the parameters' robot_type)", 0, 4)
      .AddInteger("seeds", "N",
                  "noise seeds every impulse is tried on (default " + std::to_string(defaults.seeds) + ")", 1, 1000)
      .AddInteger("first-seed", "S", "the first of them (default " + std::to_string(defaults.first_seed) + ")", 0,
                  1LL << 62)
      .AddInteger("threads", "T",
                  "threads running an impulse's seeds, 0 = all cores (default 1; the table does not depend on it)", 0,
                  1024)
      .AddText("json", "OUT", "the table as JSON (- for standard output)")
      .AddFlag("quiet", "no progress on standard error");
  return c;
}

int RunPush(const CommandLine& a) {
  CheckOutputOptions(a, {"json"});
  const std::string params_path = ConfigOption(a, "params", DataPath("configs/walk_forward.yaml"));
  walk::WalkParams params = loop::LoadWalkParams(params_path);
  params.robot_type = static_cast<int>(a.Integer("robot-type", params.robot_type));
  const loop::PushRecoverySetup setup = loop::LoadPushRecoverySetup(DataPath("configs"), params);

  loop::PushRecoveryOptions options;
  options.seeds = static_cast<int>(a.Integer("seeds", options.seeds));
  options.first_seed = static_cast<uint64_t>(a.Integer("first-seed", static_cast<long long>(options.first_seed)));
  options.threads = static_cast<int>(a.Integer("threads", 1));
  if (options.threads == 0) options.threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const std::string controller = a.String("controller", "paper");

  auto model = std::make_shared<const sim::RobotModel>(sim::LoadRobotModel(DefaultModelPath(params.robot_type)));
  common::Progress progress(a.Flag("quiet"));
  auto on_trial = [&](const loop::PushTrial& t) {
    if (t.survived)
      progress.Update("[push %-5s] %.3f N s: survived %d seeds", t.impulse_ns > 0 ? loop::ToString(t.side) : "none",
                      t.impulse_ns, options.seeds);
    else
      progress.Update("[push %-5s] %.3f N s: fell (seed %llu)", t.impulse_ns > 0 ? loop::ToString(t.side) : "none",
                      t.impulse_ns, static_cast<unsigned long long>(t.fallen_seed));
  };
  const auto start = std::chrono::steady_clock::now();
  const loop::PushRecoveryTable table = loop::MeasurePushRecovery(
      model, setup.world, setup.scenario, [&] { return ControllerOption(a, *model, params); }, options, on_trial);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.Finish();

  common::Summary s;
  for (const loop::PushLimit& limit : table.limits) s.Add(loop::ToString(limit.side), LimitSummary(limit));
  s.Add("params", params_path);
  s.Add("controller", controller);
  AddPolicyKeys(PolicyRecordOption(a), s);
  s.Add("robot_type", params.robot_type);
  s.Add("seeds", options.seeds);
  s.Add("first_seed", static_cast<long long>(options.first_seed));
  s.Add("scenario", setup.scenario_path);
  s.Add("noise", setup.noise_path);
  s.Add("timing", sim::ToString(setup.world.timing));
  s.Add("push_at_s", options.push_at_s);
  s.Add("push_duration_s", options.push_duration_s);
  s.Add("largest_ns", options.largest_ns);
  s.Add("resolution_ns", options.resolution_ns);
  s.Add("trials", table.trials);
  s.Add("threads", std::min(options.threads, options.seeds));
  s.Add("wall_time_s", wall);
  PrintSummary(a, s);
  return 0;
}

}  // namespace naowalk::cli
