#include "tools/optimize/batch_evaluator.h"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "tools/optimize/rng.h"

namespace naowalk::optimize {
namespace {

std::vector<EvaluationTask> MakeTasks(int n) {
  std::vector<EvaluationTask> tasks;
  for (int i = 0; i < n; ++i) tasks.push_back({{static_cast<double>(i), 0.5 * i}, SplitMix64(i)});
  return tasks;
}

// fitness = x0 + x1 + (seed mod 1000) / 1000: each result identifies its task.
Evaluator Identifying() {
  return [](const std::vector<double>& g, uint64_t seed) {
    return EvaluationResult{g[0] + g[1] + static_cast<double>(seed % 1000) / 1000.0, {g[0]}};
  };
}

TEST(ThreadPoolBatchEvaluator, ResultsAreWrittenByIndexForAnyThreadCount) {
  const std::vector<EvaluationTask> tasks = MakeTasks(101);
  for (int threads : {1, 2, 3, 8}) {
    ThreadPoolBatchEvaluator pool([] { return Identifying(); }, threads);
    EXPECT_EQ(pool.Parallelism(), threads);
    for (int round = 0; round < 3; ++round) {
      const auto results = pool.EvaluateBatch(tasks);
      ASSERT_EQ(results.size(), tasks.size());
      for (size_t i = 0; i < tasks.size(); ++i) {
        EXPECT_EQ(results[i].fitness, 1.5 * i + static_cast<double>(tasks[i].seed % 1000) / 1000.0);
        EXPECT_EQ(results[i].metrics, std::vector<double>{static_cast<double>(i)});
      }
    }
    EXPECT_TRUE(pool.EvaluateBatch({}).empty());
  }
}

TEST(ThreadPoolBatchEvaluator, FactoryRunsOncePerWorkerOnThatWorkersThread) {
  std::mutex mutex;
  std::set<std::thread::id> factory_threads;
  std::set<std::thread::id> eval_threads;
  int factory_calls = 0;
  {
    ThreadPoolBatchEvaluator pool(
        [&] {
          std::lock_guard<std::mutex> lock(mutex);
          ++factory_calls;
          factory_threads.insert(std::this_thread::get_id());
          return Evaluator([&](const std::vector<double>&, uint64_t) {
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
            std::lock_guard<std::mutex> lock2(mutex);
            eval_threads.insert(std::this_thread::get_id());
            return EvaluationResult{0.0, {}};
          });
        },
        4);
    pool.EvaluateBatch(MakeTasks(64));
  }
  EXPECT_EQ(factory_calls, 4);
  EXPECT_EQ(factory_threads.size(), 4u);
  EXPECT_EQ(factory_threads.count(std::this_thread::get_id()), 0u);
  for (const auto& id : eval_threads) EXPECT_EQ(factory_threads.count(id), 1u);
}

TEST(ThreadPoolBatchEvaluator, EvaluatorExceptionIsRethrownForTheLowestFailingTask) {
  std::atomic<int> calls{0};
  ThreadPoolBatchEvaluator pool(
      [&] {
        return Evaluator([&](const std::vector<double>& g, uint64_t) {
          ++calls;
          if (g[0] == 7.0 || g[0] == 30.0) throw std::runtime_error("robot exploded");
          return EvaluationResult{g[0], {}};
        });
      },
      3);
  const auto tasks = MakeTasks(40);
  try {
    pool.EvaluateBatch(tasks);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "evaluation of task 7 (seed " + std::to_string(tasks[7].seed) + ") failed: robot exploded");
  }
  EXPECT_EQ(calls.load(), 40);  // the batch finished before the rethrow
  // The pool is still usable.
  const auto ok = pool.EvaluateBatch(MakeTasks(5));
  EXPECT_EQ(ok[4].fitness, 4.0);
}

TEST(ThreadPoolBatchEvaluator, FactoryFailureThrowsFromTheConstructor) {
  EXPECT_THROW(ThreadPoolBatchEvaluator([]() -> Evaluator { throw std::runtime_error("no world"); }, 2),
               std::runtime_error);
  EXPECT_THROW(ThreadPoolBatchEvaluator([] { return Identifying(); }, -1), std::invalid_argument);
}

TEST(ThreadPoolBatchEvaluator, ZeroThreadsMeansHardwareConcurrency) {
  ThreadPoolBatchEvaluator pool([] { return Identifying(); }, 0);
  EXPECT_EQ(pool.Parallelism(), std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
}

TEST(Rng, UniformAndNormalHaveTheRightMoments) {
  // 2e5 draws: standard error of the mean ~ 0.0022 (normal), 0.00065 (uniform); 5 sigma.
  constexpr int kDraws = 200000;
  constexpr double kTol = 0.012;
  Rng rng(42);
  double su = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double u = rng.Uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    const double z = rng.Normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_NEAR(su / kDraws, 0.5, kTol);
  EXPECT_NEAR(sn / kDraws, 0.0, kTol);
  EXPECT_NEAR(sn2 / kDraws, 1.0, 2 * kTol);
}

TEST(Rng, StateRoundTripsAndSeedsAreMixed) {
  Rng a(5);
  for (int i = 0; i < 10; ++i) a.NextU64();
  Rng b(99);
  b.LoadState(a.SaveState());
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.NextU64(), b.NextU64());
  EXPECT_THROW(b.LoadState("not a state"), std::runtime_error);
  // splitmix64 reference values (Vigna's splitmix64.c with state 0 -> first output).
  EXPECT_EQ(SplitMix64(0), 0xe220a8397b1dcdafULL);
  EXPECT_NE(EvaluationSeed(1, 0, 0, 0), EvaluationSeed(1, 0, 0, 1));
  EXPECT_NE(EvaluationSeed(1, 0, 1, 0), EvaluationSeed(1, 1, 0, 0));
  EXPECT_EQ(EvaluationSeed(1, 2, 3, 4), EvaluationSeed(1, 2, 3, 4));
}

}  // namespace
}  // namespace naowalk::optimize
