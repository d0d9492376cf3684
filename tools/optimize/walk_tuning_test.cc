#include "tools/optimize/walk_tuning.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "tools/common/atomic_file.h"
#include "tools/loop/noise_file.h"
#include "tools/loop/paper_controller.h"
#include "tools/optimize/walk_tune.h"

namespace naowalk::tuning {
namespace {

const std::string kConfigs = std::string(NAOWALK_SOURCE_DIR) + "/configs";

// The forward scenario with the GA's noise, 1 s per evaluation: the problem "naowalk optimize
// --scenario forward --seconds 1" builds, tuning step length and swing height.
WalkProblem ForwardProblem() {
  WalkProblem p;
  p.model = std::make_shared<const sim::RobotModel>(
      sim::LoadRobotModel(std::string(NAOWALK_SOURCE_DIR) + "/models/nao_type0.urdf"));
  p.scenario = loop::LoadScenario(loop::ScenarioPath(kConfigs, "forward"));
  p.base_params = loop::LoadWalkParams(loop::ParamsPath(p.scenario, kConfigs));
  loop::ApplyNoise(loop::LoadNoiseConfig(kConfigs + "/noise_ga.yaml"), p.world, p.scenario);
  p.gene_names = {"step_x_m", "z_swing_m"};
  p.seconds = 1.0;
  return p;
}

TEST(WalkTuning, AGenomeSetsTheNamedParametersAndNothingElse) {
  const walk::WalkParams base;
  const walk::WalkParams p = WithGenome(base, {"step_x_m", "z_swing_m", "t_ss_s"}, {0.07, 0.031, 0.3});
  EXPECT_EQ(p.step_x_m, 0.07);
  EXPECT_EQ(p.z_swing_m, 0.031);
  EXPECT_EQ(p.t_ss_s, 0.3);
  walk::WalkParams expected = base;
  expected.step_x_m = 0.07;
  expected.z_swing_m = 0.031;
  expected.t_ss_s = 0.3;
  EXPECT_EQ(loop::WalkParamsToYaml(p), loop::WalkParamsToYaml(expected));
  EXPECT_THROW(WithGenome(base, {"step_x_m"}, {0.01, 0.02}), std::invalid_argument);
}

TEST(WalkTuning, GenesAreTheContinuousFieldsAndTheConfigsBounds) {
  const std::vector<std::string> names = GenomeNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "step_x_m"), names.end());
  EXPECT_EQ(std::find(names.begin(), names.end(), "robot_type"), names.end());  // an integer
  optimize::OptimizerConfig c;
  c.bounds = {{"t_ss_s", 0.2, 0.4}, {"step_x_m", 0.0, 0.1}};
  EXPECT_EQ(GeneNames(c), (std::vector<std::string>{"t_ss_s", "step_x_m"}));
  EXPECT_EQ(MetricNames(), (std::vector<std::string>{"distance_x_m", "deviation_y_m", "fell", "speed_x_mps"}));
}

TEST(WalkTuning, ABoundOutsideItsFieldsRangeIsRefusedWithItsPlace) {
  optimize::OptimizerConfig c;
  c.bounds = {{"step_x_m", 0.0, 0.05}, {"z0_torso_m", 0.0, 5.0}};
  try {
    CheckBoundsInsideFields(c, "ga.yaml");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("ga.yaml: bounds[1] (z0_torso_m): expected min/max in [", 0), 0u) << e.what();
  }
}

TEST(WalkTuning, AnInvalidParameterSetGetsThePenaltyWithoutWalking) {
  WalkProblem p = ForwardProblem();
  p.gene_names = {"step_x_m", "z0_torso_m"};  // a torso too high for the legs to reach
  loop::ClosedLoop closed_loop(p.model, p.world);
  const optimize::EvaluationResult r = EvaluateWalk(p, closed_loop, {0.02, 0.42}, 1);
  EXPECT_EQ(r.fitness, kInvalidFitness);
  EXPECT_EQ(r.metrics, std::vector<double>(MetricNames().size(), 0.0));
}

TEST(WalkTuning, AnEvaluationIsDeterministicBySeedAndEqualsTheClosedLoopRun) {
  const WalkProblem p = ForwardProblem();
  const std::vector<double> genome = {0.05, 0.025};
  const optimize::EvaluatorFactory factory = MakeWalkEvaluatorFactory(p);
  optimize::Evaluator first = factory(), second = factory();  // two worlds
  const optimize::EvaluationResult a = first(genome, 7);
  const optimize::EvaluationResult b = second(genome, 7);
  ASSERT_EQ(a.metrics.size(), MetricNames().size());
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_EQ(a.metrics, b.metrics);
  EXPECT_GT(a.metrics[0], 0.0);  // it walked forward
  // Another seed draws other sensor noise, so the walk differs somewhere.
  const optimize::EvaluationResult other = first(genome, 8);
  EXPECT_NE(a.metrics, other.metrics);
  // The first seed again, on the evaluator that has walked twice since: the same result. (The
  // optimiser never repeats a seed back to back on one evaluator: ClosedLoop re-beams a world
  // whose seed is unchanged without restarting its noise stream, so that would differ.)
  const optimize::EvaluationResult again = first(genome, 7);
  EXPECT_EQ(a.fitness, again.fitness);
  EXPECT_EQ(a.metrics, again.metrics);

  // The same run by hand (what naowalk optimize did before this library), bit for bit.
  const walk::WalkParams params = WithGenome(p.base_params, p.gene_names, genome);
  loop::PaperWalkController controller(*p.model, params);
  loop::ClosedLoop closed_loop(p.model, p.world);
  loop::RunOptions options;
  options.seed = 7;
  options.seconds = p.seconds;
  options.stop_on_fall = true;
  const loop::RunSummary r = closed_loop.Run(loop::ResolveParamsSteps(p.scenario, params), controller, options);
  EXPECT_EQ(a.fitness, r.fitness);
  EXPECT_EQ(a.metrics, (std::vector<double>{r.distance_x_m, r.deviation_y_m, r.fell ? 1.0 : 0.0, r.mean_speed_x_mps}));
}

// Only a parameter set the walk cannot use is an invalid candidate; any other error is a fault
// of the run and stops it, instead of every candidate scoring kInvalidFitness while the search
// goes on (issue 33, item 6).
TEST(WalkTuning, OnlyInvalidParametersAreAnInvalidCandidate) {
  WalkProblem p = ForwardProblem();
  loop::ClosedLoop closed_loop(p.model, p.world);
  p.gene_names = {"step_x_m", "z0_torso_m"};
  EXPECT_FALSE(WalkGenome(p, closed_loop, {0.02, 0.42}, 1).has_value());  // the torso out of reach
  p.gene_names = {"step_x_m", "z_swing_m"};
  p.controller = "moonwalk";  // a fault of the run, whatever the genome
  try {
    WalkGenome(p, closed_loop, {0.05, 0.025}, 1);
    FAIL() << "an unknown controller became an invalid genome";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("controller: expected one of"), std::string::npos) << e.what();
  }
  EXPECT_THROW(EvaluateWalk(p, closed_loop, {0.05, 0.025}, 1), std::invalid_argument);
}

// The files a resumed tune reads: a row that does not parse names the file and the line.
TEST(WalkTune, ResumeFilesThatDoNotParseNameTheFileAndLine) {
  const std::string dir = ::testing::TempDir();
  const std::string times = dir + "/wall_times.csv", stop = dir + "/time_budget_stop.txt";
  common::WriteFileAtomically(times, "generation,wall_s\n0,1.5\n1,3.25\n");
  EXPECT_EQ(ReadWallTimes(times), (std::vector<double>{1.5, 3.25}));
  common::WriteFileAtomically(times, "generation,wall_s\n0,1.5\n1,soon\n");
  try {
    ReadWallTimes(times);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              times + ":3: wall_s: expected \"GENERATION,SECONDS\" with a number of seconds >= 0, got \"1,soon\"");
  }
  EXPECT_TRUE(ReadWallTimes(dir + "/absent.csv").empty());
  common::WriteFileAtomically(stop, "12\n");
  EXPECT_EQ(ReadStopGeneration(stop), 12);
  common::WriteFileAtomically(stop, "12 generations\n");
  try {
    ReadStopGeneration(stop);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), stop +
                                         ":1: expected the generation count the time budget stopped at (a whole "
                                         "number >= 1), got \"12 generations\"");
  }
}

}  // namespace
}  // namespace naowalk::tuning
