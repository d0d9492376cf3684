// The push-recovery table (push_recovery.h) on a coarse bisection: the brackets the old
// build-tree tool found, and the same table and trials for any thread count.
#include "tools/loop/push_recovery.h"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/loop/controller_registry.h"
#include "tools/loop/mlp_policy.h"
#include "tools/loop/paper_controller.h"
#include "tools/loop/walk_params_file.h"

#include "tools/loop/loop_test_util.h"

namespace naowalk::loop {
namespace {

using testing::kConfigs;
using testing::Nao;

struct Measured {
  PushRecoveryTable table;
  std::vector<PushTrial> trials;
};

// The table of the paper's engine on configs/walk_forward.yaml, with a policy on top if given.
Measured Measure(const PushRecoveryOptions& options, const std::shared_ptr<const MlpPolicy>& policy = nullptr) {
  const walk::WalkParams params = LoadWalkParams(kConfigs + "/walk_forward.yaml");
  const PushRecoverySetup setup = LoadPushRecoverySetup(kConfigs, params);
  Measured run;
  run.table = MeasurePushRecovery(
      Nao(), setup.world, setup.scenario, [&] { return MakeController("paper", *Nao(), params, policy); }, options,
      [&](const PushTrial& trial) { run.trials.push_back(trial); });
  return run;
}

// Seeds 3001-3003, bisected from [0, 6] N s to 0.5 N s: four halvings, to 6/16 N s.
PushRecoveryOptions Coarse(int threads) {
  PushRecoveryOptions options;
  options.seeds = 3;
  options.first_seed = 3001;
  options.resolution_ns = 0.5;
  options.threads = threads;
  return options;
}

// The old tool (build/tools/loop/push_recovery configs/walk_forward.yaml 3 3001, bisecting to
// 0.01 N s: ten halvings, to 6/1024 N s) printed
//
//   | front | 1.770 | 1.775 |   | back | 3.650 | 3.656 |   | left | 1.711 | 1.717 |   | right | 1.875 | 1.881 |
//
// that is [302, 303], [623, 624], [292, 293] and [320, 321] in units of 6/1024 N s. A coarser
// bisection makes the same first halvings, so it ends in the interval of 6/16 N s (64 units)
// that holds these: [256, 320], [576, 640], [256, 320] and [320, 384] units. The brackets are
// multiples of 6/16, exact in binary, so they compare exactly.
TEST(PushRecovery, CoarseTableIsTheOldToolsForAnyThreadCount) {
  constexpr double kUnit = 6.0 / 1024;
  const struct {
    PushSide side;
    double survived_ns, fell_ns;
  } expected[] = {{PushSide::kFront, 256 * kUnit, 320 * kUnit},
                  {PushSide::kBack, 576 * kUnit, 640 * kUnit},
                  {PushSide::kLeft, 256 * kUnit, 320 * kUnit},
                  {PushSide::kRight, 320 * kUnit, 384 * kUnit}};
  const Measured serial = Measure(Coarse(1));
  // The walk without a push, then per side the largest impulse and four halvings.
  EXPECT_EQ(serial.table.trials, 1 + 4 * 5);
  ASSERT_EQ(serial.trials.size(), 21u);
  for (int i = 0; i < 4; ++i) {
    SCOPED_TRACE(ToString(expected[i].side));
    const PushLimit& limit = serial.table.limits[i];
    EXPECT_EQ(limit.side, expected[i].side);
    EXPECT_EQ(limit.survived_ns, expected[i].survived_ns);
    ASSERT_TRUE(limit.fell_ns.has_value());
    EXPECT_EQ(*limit.fell_ns, expected[i].fell_ns);
  }
  // Threads: 2 split the seeds unevenly (3001 and 3003 on one), 3 give each its own world,
  // restored between runs instead of rebuilt. The same trials, down to the first seed to fall.
  for (const int threads : {2, 3}) {
    SCOPED_TRACE(::testing::Message() << threads << " threads");
    const Measured parallel = Measure(Coarse(threads));
    ASSERT_EQ(parallel.trials.size(), serial.trials.size());
    for (size_t t = 0; t < serial.trials.size(); ++t) {
      SCOPED_TRACE(::testing::Message() << "trial " << t);
      EXPECT_EQ(parallel.trials[t].side, serial.trials[t].side);
      EXPECT_EQ(parallel.trials[t].impulse_ns, serial.trials[t].impulse_ns);
      EXPECT_EQ(parallel.trials[t].survived, serial.trials[t].survived);
      EXPECT_EQ(parallel.trials[t].fallen_seed, serial.trials[t].fallen_seed);
    }
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(parallel.table.limits[i].survived_ns, serial.table.limits[i].survived_ns);
      EXPECT_EQ(parallel.table.limits[i].fell_ns, serial.table.limits[i].fell_ns);
    }
  }
}

// A side that survives the largest impulse has no fall: with 0.5 N s as the largest, every
// side survives it (the walk survives 1.0 N s from every side, loop_scenarios_test), after one
// trial each.
TEST(PushRecovery, ASideThatSurvivesTheLargestImpulseHasNoFall) {
  PushRecoveryOptions options = Coarse(1);
  options.seeds = 1;
  options.largest_ns = 0.5;
  const Measured run = Measure(options);
  EXPECT_EQ(run.table.trials, 5);
  for (const PushLimit& limit : run.table.limits) {
    SCOPED_TRACE(ToString(limit.side));
    EXPECT_EQ(limit.survived_ns, 0.5);
    EXPECT_FALSE(limit.fell_ns.has_value());
  }
}

// The scenario's own pushes stay: with 6 N s from behind in it, the walk falls without the
// table's push, which is an error naming the first seed, not a table.
TEST(PushRecovery, AWalkThatFallsWithoutAPushHasNoTable) {
  const walk::WalkParams params = LoadWalkParams(kConfigs + "/walk_forward.yaml");
  PushRecoverySetup setup = LoadPushRecoverySetup(kConfigs, params);
  setup.scenario.pushes.push_back({4.0, PushDirection(PushSide::kBack) * 60.0, 0.1});
  PushRecoveryOptions options;
  options.seeds = 2;
  options.first_seed = 17;
  try {
    MeasurePushRecovery(
        Nao(), setup.world, setup.scenario, [&] { return std::make_unique<PaperWalkController>(*Nao(), params); },
        options);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "the walk falls without a push on seed 17");
  }
}

// The shipped policy (configs/policies/push_residual.yaml, README "Push recovery with a learned
// residual") against the engine alone on two of the seeds the README's table uses (95001-95010,
// which the training never played), bisected to 0.05 N s. Measured: front 2.16 -> 3.47, back
// 3.56 -> 3.80, left 1.69 -> 2.44, right 1.88 -> 2.30 N s. On all ten seeds the back side loses
// (README); on these two each side gains, and the test holds each gain.
TEST(PushRecovery, ShippedPolicyHoldsItsGain) {
  auto policy = std::make_shared<const MlpPolicy>(MlpPolicy::Load(kConfigs + "/policies/push_residual.yaml"));
  PushRecoveryOptions options;
  options.seeds = 2;
  options.first_seed = 95001;
  options.resolution_ns = 0.05;
  options.threads = 2;
  const PushRecoveryTable engine = Measure(options).table;
  const PushRecoveryTable learned = Measure(options, policy).table;
  const double least_gain[] = {1.5, 1.05, 1.4, 1.2};  // front, back, left, right
  for (int i = 0; i < 4; ++i) {
    SCOPED_TRACE(ToString(engine.limits[i].side));
    EXPECT_GE(learned.limits[i].survived_ns, least_gain[i] * engine.limits[i].survived_ns)
        << "engine " << engine.limits[i].survived_ns << " N s";
  }
}

TEST(PushRecovery, PushDirectionsPointAwayFromTheirSide) {
  EXPECT_EQ(PushDirection(PushSide::kFront), Eigen::Vector3d(-1, 0, 0));
  EXPECT_EQ(PushDirection(PushSide::kBack), Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(PushDirection(PushSide::kLeft), Eigen::Vector3d(0, -1, 0));
  EXPECT_EQ(PushDirection(PushSide::kRight), Eigen::Vector3d(0, 1, 0));
}

TEST(PushRecovery, OptionsOutOfRangeAreRefusedBeforeAnyRun) {
  for (auto change : std::vector<void (*)(PushRecoveryOptions&)>{
           [](PushRecoveryOptions& o) { o.seeds = 0; }, [](PushRecoveryOptions& o) { o.threads = 0; },
           [](PushRecoveryOptions& o) { o.resolution_ns = 0; }, [](PushRecoveryOptions& o) { o.largest_ns = -1; },
           [](PushRecoveryOptions& o) { o.push_duration_s = 0; }}) {
    PushRecoveryOptions options;
    change(options);
    int made = 0;
    EXPECT_THROW(MeasurePushRecovery(
                     Nao(), sim::WorldConfig{}, Scenario{},
                     [&]() -> std::unique_ptr<Controller> {
                       ++made;
                       return nullptr;
                     },
                     options),
                 std::invalid_argument);
    EXPECT_EQ(made, 0);
  }
}

}  // namespace
}  // namespace naowalk::loop
