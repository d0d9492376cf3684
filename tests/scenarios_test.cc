// The paper's walk engine on the simulated Nao, closed loop, scenario by scenario.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>

#include "tools/loop/closed_loop.h"
#include "tools/loop/noise_file.h"
#include "tools/loop/paper_controller.h"

namespace naowalk::loop {
namespace {

// Measured on the reference build (README): forward 0.534 m/s with configs/walk_forward.yaml.
// The floor leaves 15% for another compiler or CPU rounding differently.
constexpr double kForwardSpeedFloorMps = 0.53;  // the paper's hand-tuned speed; measured 0.581

const std::string kConfigs = std::string(NAOWALK_SOURCE_DIR) + "/configs";

std::shared_ptr<const sim::RobotModel> Nao() {
  static auto model = std::make_shared<const sim::RobotModel>(
      sim::LoadRobotModel(std::string(NAOWALK_SOURCE_DIR) + "/models/nao_type0.urdf"));
  return model;
}

struct LoadedScenario {
  Scenario scenario;
  walk::WalkParams params;
};

LoadedScenario Load(const std::string& name) {
  LoadedScenario r{LoadScenario(ScenarioPath(kConfigs, name)), {}};
  r.params = LoadWalkParams(ParamsPath(r.scenario, kConfigs));
  return r;
}

// The noise level the GA evaluates with (configs/noise_ga.yaml).
sim::WorldConfig NoisyWorld(Scenario& scenario) {
  sim::WorldConfig config;
  ApplyNoise(LoadNoiseConfig(kConfigs + "/noise_ga.yaml"), config, scenario);
  return config;
}

RunSummary Simulate(const std::string& name, uint64_t seed = 1, bool noisy = false) {
  LoadedScenario r = Load(name);
  const sim::WorldConfig config = noisy ? NoisyWorld(r.scenario) : sim::WorldConfig{};
  ClosedLoop loop(Nao(), config);
  PaperWalkController controller(*Nao(), r.params);
  RunOptions options;
  options.seed = seed;
  return loop.Run(ResolveParamsSteps(r.scenario, r.params), controller, options);
}

TEST(ScenarioTest, ForwardIsFastAndStraight) {
  const RunSummary s = Simulate("forward");
  EXPECT_FALSE(s.fell);
  EXPECT_DOUBLE_EQ(s.sim_time_s, 10.0);
  EXPECT_GT(s.mean_speed_x_mps, kForwardSpeedFloorMps);
  EXPECT_LT(std::abs(s.deviation_y_m), 0.15 * s.distance_x_m);
}

// configs/walk_forward_ga.yaml, the GA's result in SimSpark's timing (README): without noise,
// and on three noise seeds of the GA's noise, it walks without falling, faster than the
// hand-tuned set; the README's figures come from 20 fresh seeds (tools/scripts/validate_walk.sh).
// The walk of `r` on `model`: no fall and above `quiet_floor_mps` without noise, no fall and
// above `noisy_floor_mps` on the GA's noise seeds 1001-1003.
void ExpectFastAndStable(const std::shared_ptr<const sim::RobotModel>& model, LoadedScenario r, double quiet_floor_mps,
                         double noisy_floor_mps) {
  PaperWalkController controller(*model, r.params);
  ClosedLoop quiet(model, sim::WorldConfig{});
  const RunSummary s = quiet.Run(ResolveParamsSteps(r.scenario, r.params), controller, RunOptions{});
  EXPECT_FALSE(s.fell);
  EXPECT_GT(s.mean_speed_x_mps, quiet_floor_mps);
  ClosedLoop noisy(model, NoisyWorld(r.scenario));
  for (uint64_t seed : {1001u, 1002u, 1003u}) {
    SCOPED_TRACE(seed);
    RunOptions options;
    options.seed = seed;
    const RunSummary n = noisy.Run(ResolveParamsSteps(r.scenario, r.params), controller, options);
    EXPECT_FALSE(n.fell);
    EXPECT_GT(n.mean_speed_x_mps, noisy_floor_mps);
  }
}

TEST(ScenarioTest, GaTunedForwardWalkIsFasterAndStable) {
  LoadedScenario r = Load("forward");
  r.params = LoadWalkParams(kConfigs + "/walk_forward_ga.yaml");
  ExpectFastAndStable(Nao(), r, 0.78, 0.75);  // measured 0.820 without noise, 0.80-0.84 with it
}

// The forward walks tuned for the other robot types (naowalk tune; README "Tuning a walk": 20
// fresh seeds each, no fall; 0.82-0.84 m/s for types 1-3, 0.79 for type 4): no fall without noise and on three noise
// seeds, above a floor below the validated mean.
TEST(ScenarioTest, EachRobotTypesForwardWalkIsFastAndStable) {
  const struct {
    int robot_type;
    double floor_mps;  // the validated mean less 0.05
  } sets[] = {{1, 0.77}, {2, 0.78}, {3, 0.76}, {4, 0.73}};
  for (const auto& set : sets) {
    SCOPED_TRACE(set.robot_type);
    LoadedScenario r = Load("forward");
    r.params = LoadWalkParams(kConfigs + "/walk_forward_type" + std::to_string(set.robot_type) + ".yaml");
    ASSERT_EQ(r.params.robot_type, set.robot_type);
    const auto model = std::make_shared<const sim::RobotModel>(sim::LoadRobotModel(
        std::string(NAOWALK_SOURCE_DIR) + "/models/nao_type" + std::to_string(set.robot_type) + ".urdf"));
    ExpectFastAndStable(model, r, set.floor_mps, set.floor_mps);
  }
}

// Type 0's GA walk on robot type 2 (fast ankle pitch, slow ankle roll): on a real rcssserver3d
// (trainer placing, 6 walks on one connection) it fell in 4 of 6, at 3.1-6.3 s. naowalk's world
// without noise does not fall, which looked like a fidelity gap; under the GA's noise it falls on
// 11 of 20 fresh seeds (1001-1020), at 2.3-7.9 s. The walk is marginal on type 2, not mispredicted:
// the noise-free run is one draw of a chaotic outcome. This holds the noisy prediction.
TEST(ScenarioTest, TypeTwoFallsWithTypeZerosWalkAsOnTheServer) {
  LoadedScenario r = Load("forward");
  r.params = LoadWalkParams(kConfigs + "/walk_forward_ga.yaml");
  r.params.robot_type = 2;
  const auto model = std::make_shared<const sim::RobotModel>(
      sim::LoadRobotModel(std::string(NAOWALK_SOURCE_DIR) + "/models/nao_type2.urdf"));
  PaperWalkController controller(*model, r.params);
  ClosedLoop noisy(model, NoisyWorld(r.scenario));
  int falls = 0;
  for (uint64_t seed = 1001; seed <= 1010; ++seed) {
    RunOptions options;
    options.seed = seed;
    falls += noisy.Run(ResolveParamsSteps(r.scenario, r.params), controller, options).fell;
  }
  EXPECT_GE(falls, 3);  // measured 4 of these 10
}

// The omnidirectional speed map's sets (README, tools/scripts/speed_map.sh validate: 20 fresh seeds
// each, no fall) walk their direction on two of those noise seeds without falling, at 85% or
// more of the README's mean speed along the objective (m/s, rad/s for the turn).
TEST(ScenarioTest, SpeedMapSetsWalkTheirDirection) {
  const struct {
    const char* scenario;
    double readme_mean;
  } sets[] = {{"map-forward-left", 0.596},  {"map-left", 0.406},       {"map-back-left", 0.579},
              {"map-backward", 0.609},      {"map-back-right", 0.587}, {"map-right", 0.404},
              {"map-forward-right", 0.599}, {"map-turn-left", 2.571}};
  for (const auto& set : sets) {
    for (uint64_t seed : {1001u, 1002u}) {
      SCOPED_TRACE(std::string(set.scenario) + " seed " + std::to_string(seed));
      const RunSummary s = Simulate(set.scenario, seed, true);
      EXPECT_FALSE(s.fell);
      EXPECT_GT(s.progress_rate, 0.85 * set.readme_mean);
    }
  }
}

TEST(ScenarioTest, OmniTurnsRightWhileWalkingDiagonally) {
  const RunSummary s = Simulate("omni");
  EXPECT_FALSE(s.fell);
  EXPECT_GE(s.sim_time_s, 20.0);
  EXPECT_LT(s.heading_change_rad, -1.0);  // clockwise
  EXPECT_GT(s.body_forward_m, 0.5);       // forward and to its left at once
  EXPECT_GT(s.body_left_m, 0.3);
}

TEST(ScenarioTest, LateralBackwardAndTurnMoveTheCommandedWay) {
  const RunSummary lateral = Simulate("lateral");
  EXPECT_FALSE(lateral.fell);
  EXPECT_GT(lateral.deviation_y_m, 0.3);
  EXPECT_LT(std::abs(lateral.distance_x_m), 0.1);
  const RunSummary backward = Simulate("backward");
  EXPECT_FALSE(backward.fell);
  EXPECT_LT(backward.distance_x_m, -0.3);
  const RunSummary turn = Simulate("turn");
  EXPECT_FALSE(turn.fell);
  EXPECT_GT(turn.heading_change_rad, 2.0);
  EXPECT_LT(std::hypot(turn.distance_x_m, turn.deviation_y_m), 0.15);
}

TEST(ScenarioTest, StandStopAndGoAndPush) {
  const RunSummary stand = Simulate("stand");
  EXPECT_FALSE(stand.fell);
  EXPECT_EQ(stand.steps, 0);
  EXPECT_LT(std::hypot(stand.distance_x_m, stand.deviation_y_m), 0.05);
  const RunSummary stop_go = Simulate("stop-and-go");
  EXPECT_FALSE(stop_go.fell);
  EXPECT_GT(stop_go.distance_x_m, 0.4);
  const RunSummary push = Simulate("push");
  EXPECT_FALSE(push.fell);  // recovered from the shove
}

TEST(ScenarioTest, NoFallUnderSensorNoiseTenSeeds) {
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE(seed);
    EXPECT_FALSE(Simulate("forward", seed, true).fell);
    EXPECT_FALSE(Simulate("omni", seed, true).fell);
  }
}

TEST(ScenarioDeterminismTest, SameSeedSameRunDifferentSeedDifferentRun) {
  const RunSummary a = Simulate("forward", 7, true), b = Simulate("forward", 7, true);
  EXPECT_EQ(a.trajectory_hash, b.trajectory_hash);
  EXPECT_EQ(a.distance_x_m, b.distance_x_m);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_NE(a.trajectory_hash, Simulate("forward", 8, true).trajectory_hash);
}

TEST(ScenarioDeterminismTest, InterleavedWithOtherWorldsOnThreadsGivesTheSoloHash) {
  const uint64_t solo = Simulate("forward", 3, true).trajectory_hash;
  uint64_t threaded = 0;
  std::thread other([] { Simulate("omni", 5, true); });
  std::thread mine([&] { threaded = Simulate("forward", 3, true).trajectory_hash; });
  std::thread third([] { Simulate("turn", 1, false); });
  other.join();
  mine.join();
  third.join();
  EXPECT_EQ(solo, threaded);
}

TEST(ScenarioTest, ReusedLoopRepeatsItself) {
  LoadedScenario r = Load("forward");
  ClosedLoop loop(Nao(), sim::WorldConfig{});
  PaperWalkController controller(*Nao(), r.params);
  RunOptions options;
  options.seconds = 2.0;
  const uint64_t first = loop.Run(ResolveParamsSteps(r.scenario, r.params), controller, options).trajectory_hash;
  EXPECT_EQ(first, loop.Run(ResolveParamsSteps(r.scenario, r.params), controller, options).trajectory_hash);
}

// ---- Bad input ----

void ExpectConfigError(const std::function<void()>& f, const std::string& fragment) {
  try {
    f();
    FAIL() << "expected an error containing " << fragment;
  } catch (const sim::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(ScenarioBadInputTest, BadScenarioAndParamFiles) {
  ExpectConfigError([] { ParseScenario("seconds: 10\ncommands: []\n", "s.yaml"); },
                    "s.yaml: commands: expected at least one");
  ExpectConfigError([] { ParseScenario("secs: 10\ncommands:\n  - {at_s: 0, walk: true}\n", "s.yaml"); },
                    "s.yaml: secs: expected one of the keys");
  ExpectConfigError([] { ParseScenario("commands:\n  - {at_s: 0, walk: true, step_x_m: fast}\n", "s.yaml"); },
                    "s.yaml: commands[0].step_x_m: expected a number in [-0.2, 0.2] m or params, got \"fast\"");
  ExpectConfigError(
      [] { ParseScenario("commands:\n  - {at_s: 2, walk: true}\n  - {at_s: 1, walk: false}\n", "s.yaml"); },
      "commands[1].at_s: expected times in increasing order");
  ExpectConfigError([] { ParseWalkParams("t_ss_s: 0.01\n", "p.yaml"); }, "p.yaml: t_ss_s: expected a number in");
  ExpectConfigError([] { ParseWalkParams("step_length: 0.05\n", "p.yaml"); },
                    "p.yaml: step_length: expected one of the keys");
  ExpectConfigError([] { ParseWalkParams("z_swing_m: high\n", "p.yaml"); }, "p.yaml: z_swing_m: expected a number");
  ExpectConfigError([] { ParseWalkParams("servo_latency_compensation: 1.5\n", "p.yaml"); },
                    "p.yaml: servo_latency_compensation: expected");
  EXPECT_FALSE(ParseWalkParams("servo_latency_compensation: false\n", "p.yaml").servo_latency_compensation);
  EXPECT_EQ(ParseWalkParams(WalkParamsToYaml(walk::WalkParams{}), "round trip").servo_kp_per_s, 40.0);
  ExpectConfigError([] { ScenarioPath(kConfigs, "moonwalk"); },
                    "--scenario: expected one of {backward, forward, lateral");
}

// A step component is a number in its range or the word "params": a number out of range is
// reported as a range error, with the word as the other choice.
TEST(ScenarioBadInputTest, AStepOutOfRangeIsARangeError) {
  auto message = [](const std::string& command) {
    try {
      ParseScenario("commands:\n  - {at_s: 0, walk: true}\n  - " + command + "\n", "s.yaml");
    } catch (const sim::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no ConfigError");
  };
  EXPECT_EQ(message("{at_s: 1, step_x_m: 0.5}"),
            "s.yaml: commands[1].step_x_m: expected a number in [-0.2, 0.2] m or params, got \"0.5\"");
  EXPECT_EQ(message("{at_s: 1, step_y_m: -0.21}"),
            "s.yaml: commands[1].step_y_m: expected a number in [-0.2, 0.2] m or params, got \"-0.21\"");
  EXPECT_EQ(message("{at_s: 1, step_theta_rad: -2}"),
            "s.yaml: commands[1].step_theta_rad: expected a number in [-1, 1] rad or params, got \"-2\"");
  EXPECT_EQ(message("{at_s: 1, step_x_m: param}"),
            "s.yaml: commands[1].step_x_m: expected a number in [-0.2, 0.2] m or params, got \"param\"");
  EXPECT_EQ(message("{at_s: 1, step_x_m: [0.1]}"),
            "s.yaml: commands[1].step_x_m: expected a number in [-0.2, 0.2] m or params, got a sequence");
  EXPECT_EQ(message("{at_s: 1, step_x_m: }"),
            "s.yaml: commands[1].step_x_m: expected a number in [-0.2, 0.2] m or params, got nothing");
  // A step key not given is still a known key, the nearest to a slip.
  EXPECT_EQ(message("{at_s: 1, step_y: 0.1}"),
            "s.yaml: commands[1].step_y: expected a known key, got unknown key \"step_y\"; did you mean step_y_m? "
            "(the other keys: at_s, step_theta_rad, step_x_m, walk)");
  // The ends and the word are accepted.
  const Scenario s = ParseScenario(
      "commands:\n  - {at_s: 0, walk: true, step_x_m: -0.2, step_y_m: 0.2, step_theta_rad: params}\n", "s.yaml");
  ASSERT_EQ(s.commands.size(), 1u);
  EXPECT_EQ(s.commands[0].step_x_m, -0.2);
  EXPECT_EQ(s.commands[0].step_y_m, 0.2);
  EXPECT_FALSE(s.commands[0].x_from_params || s.commands[0].y_from_params);
  EXPECT_TRUE(s.commands[0].theta_from_params);
}

TEST(ScenarioBadInputTest, ObjectiveNeedsOneDirectionOrTurn) {
  const std::string commands = "commands:\n  - {at_s: 0, walk: true}\n";
  ExpectConfigError([&] { ParseScenario("objective: {}\n" + commands, "s.yaml"); },
                    "s.yaml: objective.direction_deg: expected exactly one of direction_deg (a walking direction) or "
                    "turn (left or right) in objective, got neither");
  ExpectConfigError([&] { ParseScenario("objective: {direction_deg: 90, turn: left}\n" + commands, "s.yaml"); },
                    "got both");
  ExpectConfigError([&] { ParseScenario("objective: {turn: around}\n" + commands, "s.yaml"); },
                    "s.yaml: objective.turn: expected one of left|right, got \"around\"");
  ExpectConfigError([&] { ParseScenario("objective: {direction_deg: 270}\n" + commands, "s.yaml"); },
                    "s.yaml: objective.direction_deg: expected a number in [-180, 180] deg, got \"270\"");
  ExpectConfigError([&] { ParseScenario("objective: {direction_deg: 90, speed: 1}\n" + commands, "s.yaml"); },
                    "s.yaml: objective.speed: expected one of the keys {direction_deg, turn}");
}

// A push lasts a whole number of 0.02 s ticks, or its impulse would not be force * duration
// (the episode gives the force on every tick that starts inside it): a range error naming the
// file and the key.
TEST(ScenarioBadInputTest, APushDurationIsAWholeNumberOfTicks) {
  const std::string commands = "commands:\n  - {at_s: 0, walk: true}\n";
  ExpectConfigError(
      [&] { ParseScenario(commands + "pushes:\n  - {at_s: 1, force_n: [5, 0, 0], duration_s: 0.03}\n", "s.yaml"); },
      "s.yaml: pushes[0].duration_s: expected a whole number of 0.02 s control ticks (0.02, 0.04, ...) up to 10 s, "
      "got \"0.03\"");
  ExpectConfigError(
      [&] { ParseScenario(commands + "pushes:\n  - {at_s: 1, force_n: [5, 0, 0], duration_s: 0.01}\n", "s.yaml"); },
      "s.yaml: pushes[0].duration_s: expected a whole number");
  const Scenario s =
      ParseScenario(commands + "pushes:\n  - {at_s: 1, force_n: [5, 0, 0], duration_s: 0.1}\n", "s.yaml");
  ASSERT_EQ(s.pushes.size(), 1u);
  EXPECT_EQ(s.pushes[0].duration_s, 0.1);
}

// "params" steps take the given step, component by component, before a run; a run refuses a
// scenario that still has them, so a controller never gets a step that stands for nothing.
TEST(ScenarioCommandTest, ParamsStepsAreResolvedBeforeTheRun) {
  const Scenario s = ParseScenario(
      "commands:\n  - {at_s: 0, walk: false}\n  - {at_s: 1, walk: true, step_x_m: params, step_y_m: 0.02, "
      "step_theta_rad: params}\n  - {at_s: 2, walk: true, step_x_m: 0.03, step_y_m: params}\n",
      "s.yaml");
  EXPECT_TRUE(s.HasParamsSteps());
  const Scenario r = ResolveParamsSteps(s, 0.07, -0.01, 0.2);
  EXPECT_FALSE(r.HasParamsSteps());
  const StepCommand stand = r.CommandAt(0.5), first = r.CommandAt(1.0), second = r.CommandAt(5.0);
  EXPECT_FALSE(stand.walk);
  EXPECT_EQ(stand.step_x_m, 0.0);
  EXPECT_TRUE(first.walk);
  EXPECT_EQ(first.step_x_m, 0.07);
  EXPECT_EQ(first.step_y_m, 0.02);
  EXPECT_EQ(first.step_theta_rad, 0.2);
  EXPECT_EQ(second.step_x_m, 0.03);
  EXPECT_EQ(second.step_y_m, -0.01);
  EXPECT_EQ(second.step_theta_rad, 0.0);
  // The walk parameters' step, as the paper's controller resolves it.
  walk::WalkParams params;
  params.step_x_m = 0.05;
  EXPECT_EQ(ResolveParamsSteps(s, params).CommandAt(1.0).step_x_m, 0.05);

  ClosedLoop loop(Nao(), sim::WorldConfig{});
  PaperWalkController controller(*Nao(), params);
  try {
    loop.Run(s, controller, RunOptions{});
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ResolveParamsSteps"), std::string::npos) << e.what();
  }
}

// Progress along the objective and the penalty across it, from the same displacement.
TEST(ScenarioObjectiveTest, ScoresProgressAlongTheObjective) {
  RunSummary r;
  r.sim_time_s = 10.0;
  r.distance_x_m = 1.0;
  r.deviation_y_m = 3.0;
  r.heading_change_rad = -2.0;
  Scenario scenario;
  ScoreObjective(scenario, r);  // the paper's: -|dX| + |dY|
  EXPECT_DOUBLE_EQ(r.fitness, -1.0 + 3.0);
  EXPECT_DOUBLE_EQ(r.progress, 1.0);
  scenario.objective.kind = Objective::Kind::kDirection;
  scenario.objective.direction_rad = M_PI / 2;  // left
  ScoreObjective(scenario, r);
  EXPECT_NEAR(r.progress, 3.0, 1e-12);
  EXPECT_NEAR(r.off_course_m, -1.0, 1e-12);
  EXPECT_NEAR(r.progress_rate, 0.3, 1e-12);
  EXPECT_NEAR(r.fitness, -3.0 + 1.0, 1e-12);
  scenario.objective.kind = Objective::Kind::kTurn;
  scenario.objective.turn_sign = -1.0;  // right
  r.fell = true;
  r.fall_time_s = 4.0;
  ScoreObjective(scenario, r);
  EXPECT_DOUBLE_EQ(r.progress, 2.0);
  EXPECT_NEAR(r.off_course_m, std::sqrt(10.0), 1e-12);
  EXPECT_DOUBLE_EQ(r.progress_rate, 0.5);
  EXPECT_NEAR(r.fitness, -2.0 + std::sqrt(10.0) + 100.0, 1e-12);
}

// A scenario's `params:` path: absolute as given; relative beside the scenario file first,
// then in the configs directory; otherwise an error naming every path tried.
class ScenarioParamsPathTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("naowalk_params_path_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  Scenario ScenarioWithParams(const std::string& params) {
    return LoadScenario(Write("s.yaml", "params: " + params + "\ncommands:\n  - {at_s: 0, walk: false}\n"));
  }
  std::filesystem::path dir_;
};

TEST_F(ScenarioParamsPathTest, AbsolutePathIsUsedAsGiven) {
  const std::string params = Write("elsewhere.yaml", "t_ss_s: 0.2\n");
  EXPECT_EQ(ParamsPath(ScenarioWithParams(params), kConfigs), params);
}

TEST_F(ScenarioParamsPathTest, RelativePathBesideTheScenarioComesFirst) {
  Write("walk_forward.yaml", "t_ss_s: 0.2\n");  // also in configs/: the scenario's folder wins
  EXPECT_EQ(ParamsPath(ScenarioWithParams("walk_forward.yaml"), kConfigs), (dir_ / "walk_forward.yaml").string());
  EXPECT_DOUBLE_EQ(LoadWalkParams(ParamsPath(ScenarioWithParams("walk_forward.yaml"), kConfigs)).t_ss_s, 0.2);
}

TEST_F(ScenarioParamsPathTest, RelativePathFallsBackToTheConfigsDirectory) {
  EXPECT_EQ(ParamsPath(ScenarioWithParams("walk_omni.yaml"), kConfigs), kConfigs + "/walk_omni.yaml");
  EXPECT_EQ(ParamsPath(LoadScenario(ScenarioPath(kConfigs, "forward")), kConfigs), kConfigs + "/walk_forward.yaml");
  EXPECT_EQ(ParamsPath(ParseScenario("commands:\n  - {at_s: 0, walk: false}\n", "s.yaml"), kConfigs),
            kConfigs + "/walk_default.yaml");
}

TEST_F(ScenarioParamsPathTest, MissingFileNamesTheScenarioAndEveryPathTried) {
  const std::string scenario = (dir_ / "s.yaml").string();
  ExpectConfigError([&] { ParamsPath(ScenarioWithParams("my_walk.yaml"), kConfigs); },
                    scenario + ": params: expected a readable walk parameter file, got \"my_walk.yaml\" (tried " +
                        (dir_ / "my_walk.yaml").string() + ", " + kConfigs + "/my_walk.yaml)");
  ExpectConfigError([&] { ParamsPath(ScenarioWithParams("/nonexistent/walk.yaml"), kConfigs); },
                    scenario +
                        ": params: expected a readable walk parameter file, got \"/nonexistent/walk.yaml\" "
                        "(tried /nonexistent/walk.yaml)");
}

TEST(ScenarioBadInputTest, ShippedFilesAllLoad) {
  for (const char* name : {"forward", "omni", "lateral", "backward", "turn", "stop-and-go", "stand", "push",
                           "push-recovery", "map-forward-left", "map-left", "map-back-left", "map-backward",
                           "map-back-right", "map-right", "map-forward-right", "map-turn-left"}) {
    SCOPED_TRACE(name);
    EXPECT_NO_THROW(Load(name));
  }
}

// The push-recovery walk (0.5 m/s, hand-tuned set) survives 1.0 N s on the torso over 0.1 s
// from the front, back, left and right on two noise seeds (the README's table, from
// naowalk push, bisects the limit over 10 seeds), and falls at 6 N s.
TEST(ScenarioTest, PushRecoveryWalkSurvivesOneNewtonSecondFromEverySide) {
  LoadedScenario r = Load("push-recovery");
  sim::WorldConfig config;
  ApplyNoise(LoadNoiseConfig(kConfigs + "/noise_ga.yaml"), config, r.scenario);
  ClosedLoop loop(Nao(), config);
  PaperWalkController controller(*Nao(), r.params);
  for (const Eigen::Vector3d& direction :
       {Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 1, 0)}) {
    for (const double impulse_ns : {1.0, 6.0}) {
      Scenario pushed = r.scenario;
      pushed.pushes = {{4.0, direction * impulse_ns / 0.1, 0.1}};
      for (uint64_t seed : {3001u, 3002u}) {
        SCOPED_TRACE(testing::Message() << "push " << direction.transpose() << " " << impulse_ns << " N s, seed "
                                        << seed);
        RunOptions options;
        options.seed = seed;
        const RunSummary s = loop.Run(ResolveParamsSteps(pushed, r.params), controller, options);
        EXPECT_EQ(s.fell, impulse_ns > 5.0);
        if (impulse_ns > 5.0) break;  // one seed shows that the push is felt
      }
    }
  }
}

// Sensor faults on the simulated robot: NaN or Inf readings reach the paper's controller while
// it stands or walks. It reports the fault on every such tick and holds finite targets, ODE
// never sees a non-finite command, the robot stays up, and the walk goes on once the readings
// are finite again.
TEST(ScenarioTest, NonFiniteSensorReadingsAreReportedAndHeldSafely) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  struct Corruption {
    const char* what;
    std::function<void(sim::SensorReadings&)> apply;
  };
  const std::vector<Corruption> corruptions = {
      {"NaN gyro", [](sim::SensorReadings& s) { s.gyro_T.x() = kNan; }},
      {"Inf accelerometer", [](sim::SensorReadings& s) { s.accel_T.z() = kInf; }},
      {"-Inf joint angle", [](sim::SensorReadings& s) { s.joint_angle_rad[7] = -kInf; }},
      {"NaN joint rate", [](sim::SensorReadings& s) { s.joint_rate_radps[2] = kNan; }},
      {"NaN foot force", [](sim::SensorReadings& s) { s.feet[1].force_F.z() = kNan; }},
      {"Inf centre of pressure", [](sim::SensorReadings& s) { s.feet[0].cop_F.x() = kInf; }},
  };
  const walk::WalkParams params = LoadWalkParams(kConfigs + "/walk_forward.yaml");
  for (const Corruption& corruption : corruptions) {
    for (const bool walking : {false, true}) {
      SCOPED_TRACE(std::string(corruption.what) + (walking ? ", walking" : ", standing"));
      sim::World world(Nao(), sim::WorldConfig{});
      PaperWalkController controller(*Nao(), params);
      ServoStage servo(*Nao(), controller.servo());
      sim::BeamPose beam;
      beam.joint_angle_rad = controller.InitialPose();
      world.Beam(beam);
      ControllerOutput out;
      out.q_target = beam.joint_angle_rad;
      out.joint_velocity_radps.assign(out.q_target.size(), 0.0);
      const StepCommand command{walking, walking ? params.step_x_m : 0.0, 0.0, 0.0};
      // 2 s good, then bad readings (1 s standing, 3 ticks walking), then 3 s good.
      const int bad_from = 100, bad_ticks = walking ? 3 : 50, total = 350;
      int faults = 0, faults_after_recovery = 0;
      const double x_before = world.ground_truth().T_WT.translation().x();
      for (int k = 0; k < total; ++k) {
        sim::SensorReadings readings = world.sensors();
        const bool bad = k >= bad_from && k < bad_from + bad_ticks;
        if (bad) corruption.apply(readings);
        controller.Tick(readings, command, out);
        servo.Compute(readings.joint_angle_rad, out, out.joint_velocity_radps);
        if (bad) {
          EXPECT_TRUE(out.telemetry.fault) << "tick " << k;
        }
        faults += out.telemetry.fault;
        faults_after_recovery += out.telemetry.fault && k >= bad_from + bad_ticks;
        for (double q : out.q_target) ASSERT_TRUE(std::isfinite(q)) << "tick " << k;
        for (double v : out.joint_velocity_radps) ASSERT_TRUE(std::isfinite(v)) << "tick " << k;
        world.SetJointTargets(out.q_target);
        world.SetJointVelocityCommands(out.joint_velocity_radps);
        const sim::StepStatus status = world.Step();
        ASSERT_TRUE(status == sim::StepStatus::kOk) << "tick " << k << ": " << sim::ToString(status);
      }
      EXPECT_EQ(faults, bad_ticks);
      EXPECT_EQ(faults_after_recovery, 0);
      EXPECT_FALSE(world.fallen());
      const double walked = world.ground_truth().T_WT.translation().x() - x_before;
      if (walking) {
        EXPECT_GT(walked, 1.0);  // about 0.5 m/s for 7 s, less the start
      } else {
        EXPECT_LT(std::abs(walked), 0.05);
      }
    }
  }
}

}  // namespace
}  // namespace naowalk::loop
