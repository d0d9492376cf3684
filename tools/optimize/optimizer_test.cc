#include "tools/optimize/optimizer.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>

#include "tools/common/atomic_file.h"
#include "tools/optimize/search.h"
#include "tools/optimize/test_problems.h"

namespace naowalk::optimize {
namespace {

namespace fs = std::filesystem;
using testing::BoxBounds;
using testing::SphereCentre;

// Fresh scratch directory per test.
std::string ScratchDir(const std::string& name) {
  const fs::path dir = fs::path(NAOWALK_BINARY_DIR) / "optimize_test_tmp" / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

OptimizerConfig Config(Algorithm algorithm, int dims, int population, int generations) {
  OptimizerConfig c;
  c.algorithm = algorithm;
  c.population = population;
  c.generations = generations;
  c.evaluations_per_candidate = 1;
  c.seed = 3;
  c.bounds = BoxBounds(dims);
  return c;
}

RunResult Minimise(const OptimizerConfig& c, std::function<double(const std::vector<double>&)> f, int threads = 2,
                   const std::string& out_dir = "") {
  ThreadPoolBatchEvaluator pool(
      [f] { return Evaluator([f](const std::vector<double>& x, uint64_t) {
              return EvaluationResult{f(x), {}};
            }); },
      threads);
  Optimizer optimizer(c, pool);
  RunOptions options;
  options.out_dir = out_dir;
  return optimizer.Run(options);
}

// GA, 8-D shifted sphere in [-5,5]^8 (start: mean f ~ 70): 60 x 150 generations reach the
// basin floor; the mutation step (0.1 of the range) limits the precision, so tolerance 0.05
// on f and 0.15 per coordinate (~1.5 % of the range).
constexpr double kGaSphereFTol = 0.05;
constexpr double kGaSphereXTol = 0.15;
TEST(Optimizer, GaFindsTheShiftedSphereMinimumIn8D) {
  const OptimizerConfig c = Config(Algorithm::kGa, 8, 60, 150);
  const RunResult r = Minimise(c, testing::ShiftedSphere);
  EXPECT_LT(r.best_fitness, kGaSphereFTol);
  for (size_t i = 0; i < 8; ++i) EXPECT_NEAR(r.best_genome[i], SphereCentre(i), kGaSphereXTol) << i;
  EXPECT_EQ(r.generations_done, 150);
  EXPECT_EQ(r.evaluations, 60 + 149 * (60 - c.elite_count));
}

// Re-evaluated elites (ga.reevaluate_elites) are scored again, with fresh seeds, every
// generation: every candidate of every generation costs an evaluation.
TEST(Optimizer, GaReevaluatedElitesAreScoredAgainEveryGeneration) {
  OptimizerConfig c = Config(Algorithm::kGa, 2, 20, 30);
  c.reevaluate_elites = true;
  int calls = 0;
  std::mutex mutex;
  ThreadPoolBatchEvaluator pool(
      [&] {
        return Evaluator([&](const std::vector<double>& x, uint64_t seed) {
          const std::lock_guard<std::mutex> lock(mutex);
          ++calls;
          // Noise of +-1 from the evaluation seed on a sphere: a lucky draw scores up to -1.
          return EvaluationResult{x[0] * x[0] + x[1] * x[1] + (static_cast<double>(seed % 2001) / 1000.0 - 1.0), {}};
        });
      },
      2);
  Optimizer optimizer(c, pool);
  const RunResult r = optimizer.Run(RunOptions{});
  EXPECT_EQ(r.evaluations, 20 * 30);
  EXPECT_EQ(calls, 20 * 30);
  c.reevaluate_elites = false;
  EXPECT_EQ(Minimise(c, testing::ShiftedSphere).evaluations, 20 + 29 * (20 - c.elite_count));
}

// RunOptions::stop_after (naowalk tune's wall-time budget) ends a run after the generation it
// returns true for: the result and history equal a run configured for that many generations.
TEST(Optimizer, StopAfterEndsTheRunLikeAShorterOne) {
  const OptimizerConfig long_run = Config(Algorithm::kCmaEs, 3, 8, 50);
  ThreadPoolBatchEvaluator pool(
      [] {
        return Evaluator([](const std::vector<double>& x, uint64_t) {
          return EvaluationResult{testing::ShiftedSphere(x), {}};
        });
      },
      2);
  Optimizer optimizer(long_run, pool);
  RunOptions options;
  int calls = 0;
  options.stop_after = [&](const GenerationReport& g) {
    ++calls;
    return g.generation == 2;
  };
  const RunResult stopped = optimizer.Run(options);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(stopped.generations_done, 3);
  ASSERT_EQ(stopped.history.size(), 3u);
  const RunResult short_run = Minimise(Config(Algorithm::kCmaEs, 3, 8, 3), testing::ShiftedSphere);
  EXPECT_EQ(stopped.best_genome, short_run.best_genome);
  EXPECT_EQ(stopped.evaluations, short_run.evaluations);
  ASSERT_EQ(short_run.history.size(), 3u);
  for (size_t g = 0; g < 3; ++g) EXPECT_EQ(stopped.history[g].best_genome, short_run.history[g].best_genome) << g;
}

// GA, 2-D Rosenbrock: the curved valley makes x converge slowly; 0.1 per coordinate.
constexpr double kGaRosenbrockXTol = 0.1;
TEST(Optimizer, GaFindsTheRosenbrockMinimumIn2D) {
  const OptimizerConfig c = Config(Algorithm::kGa, 2, 60, 200);
  const RunResult r = Minimise(c, testing::Rosenbrock);
  EXPECT_NEAR(r.best_genome[0], 1.0, kGaRosenbrockXTol);
  EXPECT_NEAR(r.best_genome[1], 1.0, kGaRosenbrockXTol);
}

// CMA-ES converges linearly on the sphere: 150 generations of lambda = 12 reach ~1e-11
// (seeds 3..6: 1e-13..3e-11), so 1e-9 on f and 1e-4 per coordinate.
constexpr double kCmaSphereFTol = 1e-9;
TEST(Optimizer, CmaEsFindsTheShiftedSphereMinimumIn8D) {
  const OptimizerConfig c = Config(Algorithm::kCmaEs, 8, 12, 150);
  const RunResult r = Minimise(c, testing::ShiftedSphere);
  EXPECT_LT(r.best_fitness, kCmaSphereFTol);
  for (size_t i = 0; i < 8; ++i) EXPECT_NEAR(r.best_genome[i], SphereCentre(i), 1e-4) << i;
}

// CMA-ES learns the Rosenbrock valley: 4-D, 400 generations, 1e-4 per coordinate.
constexpr double kCmaRosenbrockXTol = 1e-4;
TEST(Optimizer, CmaEsFindsTheRosenbrockMinimumIn4D) {
  const OptimizerConfig c = Config(Algorithm::kCmaEs, 4, 12, 400);
  const RunResult r = Minimise(c, testing::Rosenbrock);
  for (size_t i = 0; i < 4; ++i) EXPECT_NEAR(r.best_genome[i], 1.0, kCmaRosenbrockXTol) << i;
}

TEST(Optimizer, InitialGuessIsCandidateZeroOfTheFirstGaGeneration) {
  OptimizerConfig c = Config(Algorithm::kGa, 3, 10, 1);
  for (size_t i = 0; i < 3; ++i) c.initial_guess.push_back(SphereCentre(i));
  const RunResult r = Minimise(c, testing::ShiftedSphere);
  EXPECT_EQ(r.best_fitness, 0.0);
  EXPECT_EQ(r.best_genome, c.initial_guess);
}

// NaN fitness counts as +infinity (worst): it never becomes the best.
TEST(Optimizer, NanFitnessRanksWorst) {
  OptimizerConfig c = Config(Algorithm::kGa, 2, 10, 5);
  const RunResult r =
      Minimise(c, [](const std::vector<double>& x) { return x[0] > 0.0 ? std::nan("") : testing::ShiftedSphere(x); });
  EXPECT_TRUE(std::isfinite(r.best_fitness));
  EXPECT_LE(r.best_genome[0], 0.0);
}

// Every evaluation gets EvaluationSeed(run seed, generation, candidate, repetition) and
// a candidate's fitness is the mean of its repetitions in repetition order.
TEST(Optimizer, EvaluationSeedsAndRepetitionMeansFollowTheSpec) {
  OptimizerConfig c = Config(Algorithm::kGa, 2, 6, 1);
  c.evaluations_per_candidate = 3;
  std::mutex mutex;
  std::multiset<uint64_t> seen;
  ThreadPoolBatchEvaluator pool(
      [&] {
        return Evaluator([&](const std::vector<double>&, uint64_t seed) {
          std::lock_guard<std::mutex> lock(mutex);
          seen.insert(seed);
          return EvaluationResult{testing::SeedNoise(seed), {static_cast<double>(seed % 7)}};
        });
      },
      3);
  Optimizer optimizer(c, pool);
  const RunResult r = optimizer.Run({});
  std::multiset<uint64_t> expected;
  double best = HUGE_VAL;
  std::vector<double> best_metrics;
  for (int k = 0; k < 6; ++k) {
    double sum = 0.0, metric = 0.0;
    for (int rep = 0; rep < 3; ++rep) {
      const uint64_t s = EvaluationSeed(c.seed, 0, k, rep);
      expected.insert(s);
      sum += testing::SeedNoise(s);
      metric += static_cast<double>(s % 7);
    }
    if (sum / 3 < best) {
      best = sum / 3;
      best_metrics = {metric / 3};
    }
  }
  EXPECT_EQ(seen, expected);
  EXPECT_EQ(r.best_fitness, best);
  EXPECT_EQ(r.best_metrics, best_metrics);
  EXPECT_EQ(r.evaluations, 18);
}

// Same seed, 1, 2 and 4 threads: byte-identical history.csv and bit-identical best, for a
// noisy evaluator whose noise comes from the evaluation seed.
TEST(Optimizer, HistoryIsBitIdenticalForAnyThreadCount) {
  for (Algorithm algorithm : {Algorithm::kGa, Algorithm::kCmaEs}) {
    OptimizerConfig c = Config(algorithm, 4, 12, 15);
    c.evaluations_per_candidate = 3;
    std::map<int, std::string> histories;
    std::map<int, RunResult> results;
    const std::string base = ScratchDir("threads_" + AlgorithmName(algorithm));
    for (int threads : {1, 2, 4}) {
      const std::string dir = base + "/t" + std::to_string(threads);
      ThreadPoolBatchEvaluator pool([] { return testing::NoisySphere(0.1); }, threads);
      c.threads = threads;
      Optimizer optimizer(c, pool);
      RunOptions options;
      options.out_dir = dir;
      results[threads] = optimizer.Run(options);
      histories[threads] = common::ReadFile(dir + "/history.csv");
    }
    EXPECT_EQ(std::count(histories[1].begin(), histories[1].end(), '\n'), 16);
    for (int threads : {2, 4}) {
      EXPECT_EQ(histories[threads], histories[1]) << AlgorithmName(algorithm) << " threads " << threads;
      EXPECT_EQ(results[threads].best_genome, results[1].best_genome);
      EXPECT_EQ(results[threads].best_fitness, results[1].best_fitness);
      EXPECT_EQ(results[threads].best_metrics, results[1].best_metrics);
    }
    // The noise matters: another run seed changes the history.
    c.seed += 1;
    ThreadPoolBatchEvaluator pool([] { return testing::NoisySphere(0.1); }, 2);
    Optimizer optimizer(c, pool);
    RunOptions options;
    options.out_dir = base + "/other_seed";
    optimizer.Run(options);
    EXPECT_NE(common::ReadFile(options.out_dir + "/history.csv"), histories[1]);
  }
}

TEST(Optimizer, WritesHistoryConfigAndReportsEveryGeneration) {
  const std::string dir = ScratchDir("outputs");
  OptimizerConfig c = Config(Algorithm::kGa, 2, 8, 4);
  ThreadPoolBatchEvaluator pool([] { return testing::NoisySphere(0.0); }, 2);
  Optimizer optimizer(c, pool);
  RunOptions options;
  options.out_dir = dir;
  std::vector<GenerationReport> reports;
  options.on_generation = [&](const GenerationReport& r) { reports.push_back(r); };
  const RunResult result = optimizer.Run(options);
  ASSERT_EQ(reports.size(), 4u);
  EXPECT_EQ(reports.back().evaluations_done, result.evaluations);
  EXPECT_EQ(reports.back().eta_s, 0.0);
  EXPECT_LE(reports.back().best, reports.front().best);  // elitism: never worse
  const std::string history = common::ReadFile(dir + "/history.csv");
  EXPECT_EQ(history.substr(0, history.find('\n')), "generation,best,mean,worst,evaluations,p0,p1");
  EXPECT_EQ(ParseOptimizerConfig(common::ReadFile(dir + "/config.yaml"), "config.yaml", {}).seed, c.seed);
  EXPECT_TRUE(fs::exists(dir + "/checkpoint.bin"));
  EXPECT_FALSE(fs::exists(dir + "/checkpoint.bin.tmp"));
  EXPECT_FALSE(fs::exists(dir + "/history.csv.tmp"));
}

// history.csv with metric names: per generation the best candidate's metrics and the median
// and mean over the candidates. Metric 0 is the fitness itself and metric 1 whether it is
// above 10, so the last row can be checked against the checkpoint's last generation.
TEST(Optimizer, HistoryHoldsBestMedianAndMeanOfEachMetric) {
  const std::string dir = ScratchDir("metrics");
  OptimizerConfig c = Config(Algorithm::kGa, 2, 7, 3);
  ThreadPoolBatchEvaluator pool(
      [] {
        return Evaluator([](const std::vector<double>& x, uint64_t) {
          const double f = testing::ShiftedSphere(x);
          return EvaluationResult{f, {f, f > 10.0 ? 1.0 : 0.0}};
        });
      },
      2);
  Optimizer optimizer(c, pool);
  RunOptions options;
  options.out_dir = dir;
  options.metric_names = {"f", "high"};
  optimizer.Run(options);
  const std::string history = common::ReadFile(dir + "/history.csv");
  EXPECT_EQ(history.substr(0, history.find('\n')),
            "generation,best,mean,worst,evaluations,p0,p1,best.f,best.high,median.f,median.high,mean.f,mean.high");

  const OptimizerState state = DecodeCheckpoint(common::ReadFile(dir + "/checkpoint.bin"), "checkpoint.bin");
  ASSERT_EQ(state.history.size(), 3u);
  std::vector<double> f = state.fitness;
  std::sort(f.begin(), f.end());
  const double high = static_cast<double>(std::count_if(f.begin(), f.end(), [](double v) { return v > 10.0; })) / 7;
  const HistoryRow& last = state.history.back();
  EXPECT_EQ(last.best_metrics, (std::vector<double>{last.best, last.best > 10.0 ? 1.0 : 0.0}));
  EXPECT_EQ(last.median_metrics, (std::vector<double>{f[3], f[3] > 10.0 ? 1.0 : 0.0}));
  EXPECT_DOUBLE_EQ(last.mean_metrics[0], last.mean);
  EXPECT_DOUBLE_EQ(last.mean_metrics[1], high);
  // The CSV line is the row, %.17g.
  const std::string expected = HistoryCsv(c, state.history, options.metric_names);
  EXPECT_EQ(history, expected);
  const std::string last_line = history.substr(history.rfind('\n', history.size() - 2) + 1);
  char tail[128];
  std::snprintf(tail, sizeof tail, ",%.17g,%.17g\n", last.mean_metrics[0], last.mean_metrics[1]);
  EXPECT_EQ(last_line.substr(last_line.size() - std::strlen(tail)), tail);
}

TEST(Optimizer, MetricNamesMustMatchTheEvaluatorsMetrics) {
  OptimizerConfig c = Config(Algorithm::kGa, 2, 4, 2);
  ThreadPoolBatchEvaluator pool([] { return testing::NoisySphere(0.0); }, 1);  // 2 metrics
  Optimizer optimizer(c, pool);
  RunOptions options;
  options.metric_names = {"clean"};
  try {
    optimizer.Run(options);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "optimizer: metric_names: expected 2 names, one per metric of the evaluator, got 1");
  }
}

// A checkpoint of version 1 (NWOPTCK1, history rows without metrics) still reads; written
// again it is version 3, and its rows have empty metric fields in history.csv.
TEST(Optimizer, Version1CheckpointReadsWithoutRowMetrics) {
  const std::string v1 =
      common::ReadFile(std::string(NAOWALK_SOURCE_DIR) + "/tests/fuzz/corpus/fuzz_checkpoint/ga_2gen.bin");
  ASSERT_EQ(v1.substr(0, 8), "NWOPTCK1");
  const OptimizerState state = DecodeCheckpoint(v1, "ga_2gen.bin");
  ASSERT_FALSE(state.history.empty());
  for (const HistoryRow& row : state.history) {
    EXPECT_TRUE(row.best_metrics.empty() && row.median_metrics.empty() && row.mean_metrics.empty());
  }
  const std::string v3 = EncodeCheckpoint(state);
  EXPECT_EQ(v3.substr(0, 8), "NWOPTCK3");
  EXPECT_EQ(EncodeCheckpoint(DecodeCheckpoint(v3, "v3")), v3);
  OptimizerConfig c = Config(Algorithm::kGa, static_cast<int>(state.history[0].best_genome.size()), 2, 2);
  const std::string csv = HistoryCsv(c, state.history, {"a", "b"});
  const std::string first_row = csv.substr(csv.find('\n') + 1, csv.find('\n', csv.find('\n') + 1) - csv.find('\n') - 1);
  EXPECT_EQ(first_row.substr(first_row.size() - 6), ",,,,,,") << first_row;
}

// ---- Bad input: each throws the documented message and leaves existing files untouched.

std::map<std::string, std::string> Snapshot(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    files[e.path().filename().string()] = common::ReadFile(e.path().string());
  return files;
}

std::string RunError(const OptimizerConfig& c, const RunOptions& options, int* evaluations) {
  ThreadPoolBatchEvaluator pool(
      [evaluations] {
        return Evaluator([evaluations](const std::vector<double>& x, uint64_t) {
          ++*evaluations;  // 1 thread: no race
          return EvaluationResult{testing::ShiftedSphere(x), {}};
        });
      },
      1);
  try {
    Optimizer optimizer(c, pool);
    optimizer.Run(options);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

class OptimizerBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ScratchDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    config_ = Config(Algorithm::kGa, 2, 6, 3);
    int evaluations = 0;
    RunOptions options;
    options.out_dir = dir_;
    ASSERT_EQ(RunError(config_, options, &evaluations), "");
    before_ = Snapshot(dir_);
  }
  std::string Resume(const OptimizerConfig& c) {
    RunOptions options;
    options.out_dir = dir_;
    options.resume = true;
    evaluations_ = 0;
    return RunError(c, options, &evaluations_);
  }
  std::string dir_;
  OptimizerConfig config_;
  std::map<std::string, std::string> before_;
  int evaluations_ = 0;
};

TEST_F(OptimizerBadInput, PopulationOfOneIsRejected) {
  OptimizerConfig c = config_;
  c.population = 1;
  c.elite_count = 0;
  c.tournament_size = 1;
  EXPECT_EQ(Resume(c), "optimizer config: population: expected an integer in [2, 1000000], got \"1\"");
  EXPECT_EQ(Snapshot(dir_), before_);
}

TEST_F(OptimizerBadInput, BoundsWithMinAboveMaxAreRejected) {
  OptimizerConfig c = config_;
  c.bounds[1] = {"p1", 1.0, -1.0};
  EXPECT_EQ(Resume(c), "optimizer config: bounds[1].max: expected a number >= min = 1, got \"-1\"");
  EXPECT_EQ(Snapshot(dir_), before_);
}

TEST_F(OptimizerBadInput, UnknownParameterNameIsRejectedByTheLoader) {
  const std::string path = dir_ + "/ga.yaml";
  common::WriteFileAtomically(path, "bounds: [{name: knee, min: 0, max: 1}]\n");
  try {
    LoadOptimizerConfig(path, {"step_x"});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), path + ": bounds[0].name: expected one of {step_x}, got \"knee\"");
  }
}

TEST_F(OptimizerBadInput, ExistingResultsAreNotOverwrittenWithoutResume) {
  RunOptions options;
  options.out_dir = dir_;
  int evaluations = 0;
  EXPECT_EQ(RunError(config_, options, &evaluations),
            dir_ +
                ": already holds results (checkpoint.bin or history.csv); pass --resume to continue "
                "that run or choose another directory");
  EXPECT_EQ(evaluations, 0);
  EXPECT_EQ(Snapshot(dir_), before_);
}

TEST_F(OptimizerBadInput, UnwritableOutputDirectoryIsNamedBeforeAnyEvaluation) {
  // A path below a regular file cannot be created, even by root.
  common::WriteFileAtomically(dir_ + "/plain_file", "x");
  before_ = Snapshot(dir_);
  RunOptions options;
  options.out_dir = dir_ + "/plain_file/out";
  int evaluations = 0;
  const std::string error = RunError(config_, options, &evaluations);
  EXPECT_EQ(error.rfind(options.out_dir + ": cannot create output directory: ", 0), 0u) << error;
  EXPECT_EQ(evaluations, 0);
  EXPECT_EQ(Snapshot(dir_), before_);
}

TEST_F(OptimizerBadInput, CheckpointFromAnotherConfigurationIsRefused) {
  OptimizerConfig c = config_;
  c.seed = 4;
  const std::string error = Resume(c);
  const std::string prefix = dir_ + "/checkpoint.bin: checkpoint is from another configuration (fingerprint ";
  EXPECT_EQ(error.rfind(prefix, 0), 0u) << error;
  char expected[64];
  std::snprintf(expected, sizeof(expected), ", expected %016llx)",
                static_cast<unsigned long long>(ConfigFingerprint(c)));
  EXPECT_NE(error.find(expected), std::string::npos) << error;
  EXPECT_EQ(evaluations_, 0);
  EXPECT_EQ(Snapshot(dir_), before_);
}

TEST_F(OptimizerBadInput, TruncatedCheckpointIsReportedAsCorrupt) {
  const std::string path = dir_ + "/checkpoint.bin";
  std::string bytes = before_.at("checkpoint.bin");
  bytes.resize(bytes.size() - 5);
  common::WriteFileAtomically(path, bytes);
  before_ = Snapshot(dir_);
  const size_t payload = before_.at("checkpoint.bin").size() + 5 - 24;
  EXPECT_EQ(Resume(config_), path + ": expected " + std::to_string(payload) + " payload bytes, got " +
                                 std::to_string(payload - 5) + " (truncated or corrupt)");
  EXPECT_EQ(evaluations_, 0);
  EXPECT_EQ(Snapshot(dir_), before_);
}

TEST_F(OptimizerBadInput, FlippedByteInCheckpointIsReportedAsCorrupt) {
  const std::string path = dir_ + "/checkpoint.bin";
  for (size_t pos : {size_t{3}, size_t{40}, before_.at("checkpoint.bin").size() - 1}) {
    std::string bytes = before_.at("checkpoint.bin");
    bytes[pos] = static_cast<char>(bytes[pos] ^ 0x10);
    common::WriteFileAtomically(path, bytes);
    const auto snapshot = Snapshot(dir_);
    const std::string error = Resume(config_);
    EXPECT_EQ(error.rfind(path + ": expected ", 0), 0u) << error;
    EXPECT_NE(error.find("(corrupt)"), std::string::npos) << error;
    EXPECT_EQ(evaluations_, 0);
    EXPECT_EQ(Snapshot(dir_), snapshot);
  }
}

TEST_F(OptimizerBadInput, ResumeWithoutCheckpointIsRefused) {
  fs::remove(dir_ + "/checkpoint.bin");
  before_ = Snapshot(dir_);
  EXPECT_EQ(Resume(config_), dir_ + "/checkpoint.bin: cannot resume: no checkpoint (run without --resume to start)");
  EXPECT_EQ(Snapshot(dir_), before_);
}

TEST_F(OptimizerBadInput, EvaluatorFailureLeavesTheLastCheckpointResumable) {
  OptimizerConfig c = config_;
  c.generations = 6;
  ThreadPoolBatchEvaluator failing(
      [] {
        return Evaluator(
            [](const std::vector<double>&, uint64_t) -> EvaluationResult { throw std::runtime_error("sim died"); });
      },
      1);
  Optimizer optimizer(c, failing);
  RunOptions options;
  options.out_dir = dir_;
  options.resume = true;
  try {
    optimizer.Run(options);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("failed: sim died"), std::string::npos) << e.what();
  }
  EXPECT_EQ(before_.at("checkpoint.bin"), common::ReadFile(dir_ + "/checkpoint.bin"));
  EXPECT_EQ(Resume(c), "");
}

}  // namespace
}  // namespace naowalk::optimize

// ---- UH-CMA-ES (cma_es.noise_handling) and the evaluation budget.

namespace naowalk::optimize {
namespace {

// Remeasuring without noise reorders nothing, so s < 0; independent remeasurements (noise
// only) reorder as much as chance allows, so s > 0 on average.
TEST(RankChangeNoise, NegativeWithoutNoisePositiveForPureNoise) {
  std::vector<double> f(12);
  for (size_t k = 0; k < f.size(); ++k) f[k] = static_cast<double>(k * 7 % 12);
  const std::vector<double> same(f.begin(), f.begin() + 4);
  EXPECT_LT(RankChangeNoise(f, same, 0.2), 0.0);
  Rng rng(5);
  double sum = 0.0;
  const int trials = 400;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> a(12), b(4);
    for (double& v : a) v = rng.Normal();
    for (double& v : b) v = rng.Normal();
    sum += RankChangeNoise(a, b, 0.2);
  }
  EXPECT_GT(sum / trials, 1.0);
  EXPECT_EQ(RankChangeNoise(f, {}, 0.2), 0.0);
}

OptimizerConfig UhConfig(int generations) {
  OptimizerConfig c = Config(Algorithm::kCmaEs, 4, 12, generations);
  c.cma_noise.enabled = true;
  c.cma_noise.max_evaluations_per_candidate = 8;
  return c;
}

// Evaluator calls of each generation, from the history's running total.
std::vector<int64_t> EvaluationsPerGeneration(const std::string& history_csv) {
  std::vector<int64_t> per_generation;
  int64_t previous = 0;
  size_t line_start = history_csv.find('\n') + 1;
  while (line_start < history_csv.size()) {
    size_t field = line_start;
    for (int comma = 0; comma < 4; ++comma) field = history_csv.find(',', field) + 1;
    const int64_t total = std::stoll(history_csv.substr(field, history_csv.find(',', field) - field));
    per_generation.push_back(total - previous);
    previous = total;
    line_start = history_csv.find('\n', line_start) + 1;
  }
  return per_generation;
}

// Noise that swamps the sphere's differences raises the evaluations per candidate to the cap;
// without noise they stay at evaluations_per_candidate, and only lambda_reev candidates (0.3
// lambda, rounded at random) are measured twice.
TEST(Optimizer, UhCmaEsRaisesEvaluationsOnlyWhenNoiseDominates) {
  const OptimizerConfig c = UhConfig(25);
  const std::string base = ScratchDir("uh_cma");
  for (double noise : {0.0, 1000.0}) {
    ThreadPoolBatchEvaluator pool([noise] { return testing::NoisySphere(noise); }, 2);
    Optimizer optimizer(c, pool);
    RunOptions options;
    options.out_dir = base + (noise > 0 ? "/noisy" : "/clean");
    optimizer.Run(options);
    const std::vector<int64_t> per_generation =
        EvaluationsPerGeneration(common::ReadFile(options.out_dir + "/history.csv"));
    ASSERT_EQ(per_generation.size(), 25u);
    if (noise == 0.0) {
      for (int64_t e : per_generation) {
        EXPECT_GE(e, 12 + 3);
        EXPECT_LE(e, 12 + 4);
      }
    } else {
      // 12 candidates at the cap of 8, 3 or 4 of them twice.
      EXPECT_GE(per_generation.back(), 8 * (12 + 3));
    }
  }
}

// On a noisy sphere (noise sd 2, about the initial spread of f/10) UH-CMA-ES still converges:
// the clean value of the last mean's best candidate is near the minimum.
TEST(Optimizer, UhCmaEsFindsTheNoisySphereMinimum) {
  const OptimizerConfig c = UhConfig(60);
  ThreadPoolBatchEvaluator pool([] { return testing::NoisySphere(2.0); }, 2);
  Optimizer optimizer(c, pool);
  const std::string dir = ScratchDir("uh_cma_converges");
  RunOptions options;
  options.out_dir = dir;
  optimizer.Run(options);
  const OptimizerState state = DecodeCheckpoint(common::ReadFile(dir + "/checkpoint.bin"), "checkpoint.bin");
  std::vector<double> mean(4);
  for (size_t i = 0; i < 4; ++i) mean[i] = -5.0 + 10.0 * state.cma.mean[i];
  EXPECT_LT(testing::ShiftedSphere(mean), 0.5) << "sigma " << state.cma.sigma;
  // Near the optimum the noise dominates, so the evaluations per candidate reached the cap.
  EXPECT_EQ(state.cma.evaluations_per_candidate, 8.0);
}

TEST(Optimizer, UhCmaEsHistoryIsBitIdenticalForAnyThreadCountAndResumesExactly) {
  const std::string base = ScratchDir("uh_cma_threads");
  std::map<int, std::string> histories;
  for (int threads : {1, 3}) {
    ThreadPoolBatchEvaluator pool([] { return testing::NoisySphere(5.0); }, threads);
    OptimizerConfig c = UhConfig(12);
    c.threads = threads;
    Optimizer optimizer(c, pool);
    RunOptions options;
    options.out_dir = base + "/t" + std::to_string(threads);
    optimizer.Run(options);
    histories[threads] = common::ReadFile(options.out_dir + "/history.csv");
  }
  EXPECT_EQ(histories[3], histories[1]);
  // 5 generations, then resumed to 12.
  ThreadPoolBatchEvaluator pool([] { return testing::NoisySphere(5.0); }, 2);
  RunOptions options;
  options.out_dir = base + "/resumed";
  Optimizer(UhConfig(5), pool).Run(options);
  options.resume = true;
  Optimizer(UhConfig(12), pool).Run(options);
  EXPECT_EQ(common::ReadFile(options.out_dir + "/history.csv"), histories[1]);
}

// The run stops at the end of the generation that reaches the budget: GA with 10 candidates
// and 2 kept elites costs 10, then 8 a generation, so 100 are reached after 13 generations.
TEST(Optimizer, EvaluationBudgetStopsTheRunAtTheEndOfAGeneration) {
  OptimizerConfig c = Config(Algorithm::kGa, 2, 10, 1000);
  c.evaluation_budget = 100;
  const RunResult r = Minimise(c, testing::ShiftedSphere);
  EXPECT_EQ(r.evaluations, 10 + 12 * 8);
  EXPECT_EQ(r.generations_done, 13);
}

}  // namespace
}  // namespace naowalk::optimize
