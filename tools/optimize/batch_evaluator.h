#pragma once

// Fitness evaluation for the optimiser. The optimiser knows nothing of the simulator: a
// candidate's fitness comes from a user callback, run in parallel by a BatchEvaluator.

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace naowalk::optimize {

// Outcome of one evaluation.
struct EvaluationResult {
  // Minimised. NaN is treated as +infinity (worst) by the optimiser.
  double fitness = 0.0;
  // Opaque extra numbers (e.g. distance in m, fell 0/1, speed in m/s), averaged over the
  // repetitions of a candidate and kept with the best candidate. Every call of one run
  // must return the same number of metrics.
  std::vector<double> metrics;
};

// Evaluates one genome (in parameter units, inside the bounds) with one evaluation seed
// (all randomness of the evaluation, e.g. sensor noise, must come from it). May throw; the
// batch evaluator reports the exception.
using Evaluator = std::function<EvaluationResult(const std::vector<double>& genome, uint64_t evaluation_seed)>;

// Makes an independent evaluator (its own simulated world). Each worker thread calls it
// once, on that thread, so evaluators never share state.
using EvaluatorFactory = std::function<Evaluator()>;

// One evaluator call of a batch.
struct EvaluationTask {
  std::vector<double> genome;
  uint64_t seed = 0;
};

// Evaluates a batch; results[i] belongs to tasks[i], whatever the scheduling.
class BatchEvaluator {
 public:
  virtual ~BatchEvaluator() = default;
  // Throws std::runtime_error naming the first failing task (lowest index) after the whole
  // batch has finished, if any evaluator call threw.
  virtual std::vector<EvaluationResult> EvaluateBatch(const std::vector<EvaluationTask>& tasks) = 0;
  // Number of evaluations that can run at once (for progress estimates only).
  virtual int Parallelism() const = 0;
};

// Runs a batch on a fixed set of std::threads pulling task indices from a shared counter.
// Each thread owns the evaluator its factory call returned. Results are written by index,
// so they do not depend on the thread count or on scheduling.
class ThreadPoolBatchEvaluator : public BatchEvaluator {
 public:
  // threads = 0 means std::thread::hardware_concurrency() (at least 1). Starts the workers
  // and waits until each has built its evaluator. Throws std::invalid_argument for
  // threads < 0 and std::runtime_error if a factory call throws (after joining all workers).
  ThreadPoolBatchEvaluator(EvaluatorFactory factory, int threads);
  ~ThreadPoolBatchEvaluator() override;
  ThreadPoolBatchEvaluator(const ThreadPoolBatchEvaluator&) = delete;
  ThreadPoolBatchEvaluator& operator=(const ThreadPoolBatchEvaluator&) = delete;

  // Not reentrant: call from one thread at a time.
  std::vector<EvaluationResult> EvaluateBatch(const std::vector<EvaluationTask>& tasks) override;
  int Parallelism() const override { return static_cast<int>(workers_.size()); }

 private:
  void WorkerLoop(int worker, EvaluatorFactory factory);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable work_cv_;
  std::condition_variable done_cv_;
  // Guarded by mutex_.
  int ready_workers_ = 0;
  std::string factory_error_;
  uint64_t batch_id_ = 0;
  bool stop_ = false;
  const std::vector<EvaluationTask>* tasks_ = nullptr;
  std::vector<EvaluationResult>* results_ = nullptr;
  std::vector<std::string>* errors_ = nullptr;
  size_t next_task_ = 0;
  size_t tasks_done_ = 0;
};

}  // namespace naowalk::optimize
