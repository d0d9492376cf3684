// The push-recovery table: the largest impulse on the torso that a walk survives from the front,
// back, left and right. The push-recovery scenario (configs/scenarios/push-recovery.yaml: walk
// forward at 0.5 m/s from x = -10) takes a push at 4 s over 0.1 s along one field axis; an
// impulse is survived when the walk does not fall on any of the noise seeds until the scenario
// ends (7.1 s: the 3 s after the push). Each side's limit is bisected in [0, 6] N s to 0.01 N s.
// The robot starts facing +x and its heading at 4 s stays within the beam-noise yaw (10 deg)
// and a few degrees of drift, so the field axes are its own to within that.
//
// `naowalk push` prints the table (tools/cli/cmd_push.cc); any controller can be measured, one
// per thread, made by the caller.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "sim/world.h"
#include "tools/loop/controller.h"
#include "tools/loop/scenario.h"
#include "walk/walk_params.h"

namespace naowalk::loop {

// Where the push comes from. The force points away from that side: from the front it pushes
// the robot backward (-x), from the left to its right (-y).
enum class PushSide { kFront, kBack, kLeft, kRight };
inline constexpr std::array<PushSide, 4> kPushSides = {PushSide::kFront, PushSide::kBack, PushSide::kLeft,
                                                       PushSide::kRight};
// "front", "back", "left", "right".
const char* ToString(PushSide side);
// The push's unit direction in the world frame (the field axes).
Eigen::Vector3d PushDirection(PushSide side);

// The experiment's settings; the defaults are the table's definition (README, Push recovery).
struct PushRecoveryOptions {
  int seeds = 10;  // every impulse is tried on seeds first_seed .. first_seed + seeds - 1
  uint64_t first_seed = 3001;
  double push_at_s = 4.0;        // the push's start, s into the scenario: well into steady walking
  double push_duration_s = 0.1;  // the push is a constant force of impulse / duration (s)
  double largest_ns = 6.0;       // the largest impulse tried (N s); a side that survives it has no fall
  // The bisection stops when the survived and the fallen impulse are at most this far apart
  // (N s). Each halving costs one impulse on every seed; 0.01 takes 10 from [0, 6].
  double resolution_ns = 0.01;
  // Threads that run one impulse's seeds (at most `seeds` are used). The table does not depend
  // on it: the same seeds run, each on a controller and world of its own.
  int threads = 1;
};

// One impulse from one side, tried on every seed.
struct PushTrial {
  PushSide side = PushSide::kFront;
  double impulse_ns = 0.0;  // 0 for the walk without a push (the check before the table; side kFront)
  bool survived = false;
  uint64_t fallen_seed = 0;  // the first seed (in seed order) that fell, when !survived
};

// One side of the table.
struct PushLimit {
  PushSide side = PushSide::kFront;
  double survived_ns = 0.0;       // the largest impulse survived on every seed (N s)
  std::optional<double> fell_ns;  // the smallest that fell on a seed; none when largest_ns was survived
};

struct PushRecoveryTable {
  std::array<PushLimit, 4> limits;  // in kPushSides order
  int trials = 0;                   // impulses tried, the walk without a push included
};

// The scenario and world the table is defined on: configs/scenarios/push-recovery.yaml in
// `configs_dir`, with configs/noise_ga.yaml applied (the sensor noise into the default world,
// the beam noise into the scenario) and its steps resolved with `params`.
struct PushRecoverySetup {
  Scenario scenario;
  sim::WorldConfig world;
  std::string scenario_path, noise_path;  // the files read
};
// Throws what LoadScenario and LoadNoiseConfig throw (sim::ConfigError naming the file).
PushRecoverySetup LoadPushRecoverySetup(const std::string& configs_dir, const walk::WalkParams& params);

// Makes one controller for one thread's runs; called on the calling thread only.
using ControllerMaker = std::function<std::unique_ptr<Controller>()>;
// Called after every trial, on the calling thread (progress).
using PushTrialCallback = std::function<void(const PushTrial&)>;

// The table for the controllers `make_controller` makes, on `model` in `world` walking
// `scenario` (no "params" steps left: ResolveParamsSteps), with its own pushes kept and one
// more added per trial. First the walk is run without a push; then, per side, the largest
// impulse is tried, and if a seed falls, [0, largest_ns] is bisected until its ends are within
// resolution_ns: survival need not be monotonic in the impulse, so this finds a boundary, not
// necessarily the only one. The same inputs give the same table for any options.threads.
// Throws std::invalid_argument for options out of range (naming the field) and
// std::runtime_error naming the seed when the walk falls without a push.
PushRecoveryTable MeasurePushRecovery(std::shared_ptr<const sim::RobotModel> model, const sim::WorldConfig& world,
                                      const Scenario& scenario, const ControllerMaker& make_controller,
                                      const PushRecoveryOptions& options, const PushTrialCallback& on_trial = {});

}  // namespace naowalk::loop
