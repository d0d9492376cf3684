// optimize_test_driver: runs the optimiser on a noisy 4-D shifted sphere, for the resume
// (SIGKILL) and MPI tests.
//   optimize_test_driver <out_dir> [--resume] [--threads N] [--mpi] [--algorithm ga|cma_es]
//                        [--generations N] [--population N] [--sleep-ms N] [--seed N]
//                        [--noise-handling] [--noise SD]
// Prints "best <fitness>" and exits 0; on error prints the message and exits 1; bad
// arguments exit 2.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>

#include "tools/optimize/optimizer.h"
#include "tools/optimize/test_problems.h"
#ifdef NAOWALK_HAVE_MPI
#include "tools/optimize/mpi_batch_evaluator.h"
#endif

namespace {

namespace opt = naowalk::optimize;

int Usage(const std::string& why) {
  std::fprintf(stderr,
               "optimize_test_driver: %s\nusage: optimize_test_driver <out_dir> [--resume] [--threads N] "
               "[--mpi] [--algorithm ga|cma_es] [--generations N] [--population N] [--sleep-ms N] "
               "[--seed N] [--noise-handling] [--noise SD]\n",
               why.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_dir;
  bool resume = false, mpi = false;
  int threads = 1, sleep_ms = 0;
  double noise_sd = 0.05;
  opt::OptimizerConfig config;
  config.population = 16;
  config.generations = 12;
  config.evaluations_per_candidate = 2;
  config.seed = 7;
  config.bounds = opt::testing::BoxBounds(4);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + ": expected a value, got nothing");
      return argv[++i];
    };
    try {
      if (a == "--resume")
        resume = true;
      else if (a == "--mpi")
        mpi = true;
      else if (a == "--threads")
        threads = std::stoi(next());
      else if (a == "--sleep-ms")
        sleep_ms = std::stoi(next());
      else if (a == "--generations")
        config.generations = std::stoi(next());
      else if (a == "--population")
        config.population = std::stoi(next());
      else if (a == "--seed")
        config.seed = std::stoull(next());
      else if (a == "--noise-handling")
        config.cma_noise.enabled = true;
      else if (a == "--noise")
        noise_sd = std::stod(next());
      else if (a == "--algorithm") {
        const std::string v = next();
        if (v == "ga")
          config.algorithm = opt::Algorithm::kGa;
        else if (v == "cma_es")
          config.algorithm = opt::Algorithm::kCmaEs;
        else
          return Usage("--algorithm: expected ga or cma_es, got " + v);
      } else if (!a.empty() && a[0] == '-')
        return Usage("unknown option " + a);
      else if (out_dir.empty())
        out_dir = a;
      else
        return Usage("unexpected argument " + a);
    } catch (const std::exception& e) {
      return Usage(a + ": " + e.what());
    }
  }
  if (out_dir.empty()) return Usage("expected an output directory");
  config.threads = threads;
  const opt::EvaluatorFactory factory = [sleep_ms, noise_sd] { return opt::testing::NoisySphere(noise_sd, sleep_ms); };
  try {
#ifdef NAOWALK_HAVE_MPI
    // Declared first so MPI is finalised after the evaluator has sent its stop message.
    std::unique_ptr<opt::MpiSession> session;
#endif
    std::unique_ptr<opt::BatchEvaluator> evaluator;
#ifdef NAOWALK_HAVE_MPI
    if (mpi) {
      session = std::make_unique<opt::MpiSession>(&argc, &argv);
      auto mpi_evaluator = std::make_unique<opt::MpiBatchEvaluator>(factory, threads);
      if (mpi_evaluator->is_root())
        std::fprintf(stderr, "optimize_test_driver: MPI with %d ranks x %d threads\n", session->size(), threads);
      if (!mpi_evaluator->is_root()) {
        mpi_evaluator->ServeUntilStopped();
        return 0;
      }
      evaluator = std::move(mpi_evaluator);
    }
#else
    if (mpi) return Usage("--mpi: this build has no MPI (configure with -DNAOWALK_WITH_MPI=ON)");
#endif
    if (!evaluator) evaluator = std::make_unique<opt::ThreadPoolBatchEvaluator>(factory, threads);
    opt::Optimizer optimizer(config, *evaluator);
    opt::RunOptions options;
    options.out_dir = out_dir;
    options.resume = resume;
    const opt::RunResult result = optimizer.Run(options);
    std::printf("best %.17g after %d generations, %lld evaluations\n", result.best_fitness, result.generations_done,
                static_cast<long long>(result.evaluations));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "optimize_test_driver: %s\n", e.what());
    return 1;
  }
}
