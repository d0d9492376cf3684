// Optimiser overhead per generation with a trivial evaluator, and thread scaling of the
// batch evaluator with an evaluator that burns ~1 ms of CPU.

#include <benchmark/benchmark.h>

#include <time.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include "tools/optimize/optimizer.h"
#include "tools/optimize/test_problems.h"

namespace {

namespace opt = naowalk::optimize;

opt::OptimizerConfig Config(opt::Algorithm algorithm, int population, int generations) {
  opt::OptimizerConfig c;
  c.algorithm = algorithm;
  c.population = population;
  c.generations = generations;
  c.evaluations_per_candidate = 3;
  c.bounds = opt::testing::BoxBounds(8);
  return c;
}

// One run of `generations` generations of the paper's setup (8 parameters, 3 repetitions)
// with a trivial evaluator on 1 thread; time per generation = time / generations.
// arg 0: 0 = no output dir, 1 = checkpoint + history written every generation.
void BM_OverheadPerGeneration(benchmark::State& state, opt::Algorithm algorithm) {
  constexpr int kGenerations = 50;
  const bool write = state.range(1) != 0;
  const opt::OptimizerConfig c = Config(algorithm, static_cast<int>(state.range(0)), kGenerations);
  opt::ThreadPoolBatchEvaluator pool(
      [] {
        return opt::Evaluator([](const std::vector<double>& x, uint64_t) { return opt::EvaluationResult{x[0], {}}; });
      },
      1);
  const std::string dir = "/tmp/naowalk_optimize_benchmark";
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove_all(dir);
    state.ResumeTiming();
    opt::Optimizer optimizer(c, pool);
    opt::RunOptions options;
    if (write) options.out_dir = dir;
    benchmark::DoNotOptimize(optimizer.Run(options));
  }
  state.SetItemsProcessed(state.iterations() * kGenerations);  // items/s = generations/s
  std::filesystem::remove_all(dir);
}
BENCHMARK_CAPTURE(BM_OverheadPerGeneration, ga, opt::Algorithm::kGa)
    ->Args({40, 0})
    ->Args({40, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_OverheadPerGeneration, cma_es, opt::Algorithm::kCmaEs)
    ->Args({40, 0})
    ->Args({40, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Spins for ~1 ms of thread CPU time.
double BurnOneMillisecond() {
  auto cpu_s = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
  };
  const double t0 = cpu_s();
  double acc = 0.0;
  int i = 0;
  while (cpu_s() - t0 < 1e-3) {
    for (int k = 0; k < 100; ++k) acc += std::sin(++i * 1e-3);
    benchmark::DoNotOptimize(acc);
  }
  return acc;
}

// A batch of 120 ~1 ms evaluations (one generation of population 40 x 3) on N threads.
void BM_ThreadScaling(benchmark::State& state) {
  opt::ThreadPoolBatchEvaluator pool(
      [] {
        return opt::Evaluator([](const std::vector<double>&, uint64_t) {
          return opt::EvaluationResult{BurnOneMillisecond(), {}};
        });
      },
      static_cast<int>(state.range(0)));
  std::vector<opt::EvaluationTask> tasks(120, opt::EvaluationTask{std::vector<double>(8, 0.0), 1});
  for (auto _ : state) benchmark::DoNotOptimize(pool.EvaluateBatch(tasks));
  state.SetItemsProcessed(state.iterations() * 120);  // evaluations/s
}
BENCHMARK(BM_ThreadScaling)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
