#include "tools/optimize/batch_evaluator.h"

#include <stdexcept>

namespace naowalk::optimize {

ThreadPoolBatchEvaluator::ThreadPoolBatchEvaluator(EvaluatorFactory factory, int threads) {
  if (threads < 0)
    throw std::invalid_argument("ThreadPoolBatchEvaluator: threads: expected an integer >= 0, got " +
                                std::to_string(threads));
  if (!factory) throw std::invalid_argument("ThreadPoolBatchEvaluator: factory: expected a callable, got empty");
  int n = threads;
  if (n == 0) n = static_cast<int>(std::thread::hardware_concurrency());
  if (n < 1) n = 1;
  for (int i = 0; i < n; ++i) workers_.emplace_back(&ThreadPoolBatchEvaluator::WorkerLoop, this, i, factory);
  std::unique_lock<std::mutex> lock(mutex_);
  done_cv_.wait(lock, [&] { return ready_workers_ == n; });
  if (!factory_error_.empty()) {
    const std::string error = factory_error_;
    stop_ = true;
    lock.unlock();
    work_cv_.notify_all();
    for (auto& w : workers_) w.join();
    throw std::runtime_error(error);
  }
}

ThreadPoolBatchEvaluator::~ThreadPoolBatchEvaluator() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  work_cv_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPoolBatchEvaluator::WorkerLoop(int worker, EvaluatorFactory factory) {
  // Build this worker's own evaluator on its own thread.
  Evaluator evaluator;
  std::string error;
  try {
    evaluator = factory();
    if (!evaluator) error = "evaluator factory returned an empty evaluator";
  } catch (const std::exception& e) {
    error = std::string("evaluator factory failed on worker ") + std::to_string(worker) + ": " + e.what();
  } catch (...) {
    error = "evaluator factory failed on worker " + std::to_string(worker) + " with a non-std exception";
  }
  uint64_t seen_batch = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  if (!error.empty() && factory_error_.empty()) factory_error_ = error;
  ++ready_workers_;
  done_cv_.notify_all();
  if (!error.empty()) return;
  for (;;) {
    work_cv_.wait(lock, [&] { return stop_ || (batch_id_ != seen_batch && tasks_ && next_task_ < tasks_->size()); });
    if (stop_) return;
    // Pull tasks until the batch is drained.
    while (tasks_ && next_task_ < tasks_->size()) {
      const size_t i = next_task_++;
      const EvaluationTask& task = (*tasks_)[i];
      lock.unlock();
      EvaluationResult result;
      std::string task_error;
      try {
        result = evaluator(task.genome, task.seed);
      } catch (const std::exception& e) {
        task_error = e.what();
      } catch (...) {
        task_error = "non-std exception";
      }
      lock.lock();
      (*results_)[i] = std::move(result);
      (*errors_)[i] = std::move(task_error);
      if (++tasks_done_ == tasks_->size()) done_cv_.notify_all();
    }
    seen_batch = batch_id_;
  }
}

std::vector<EvaluationResult> ThreadPoolBatchEvaluator::EvaluateBatch(const std::vector<EvaluationTask>& tasks) {
  std::vector<EvaluationResult> results(tasks.size());
  std::vector<std::string> errors(tasks.size());
  if (tasks.empty()) return results;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    tasks_ = &tasks;
    results_ = &results;
    errors_ = &errors;
    next_task_ = 0;
    tasks_done_ = 0;
    ++batch_id_;
    work_cv_.notify_all();
    done_cv_.wait(lock, [&] { return tasks_done_ == tasks.size(); });
    tasks_ = nullptr;
    results_ = nullptr;
    errors_ = nullptr;
  }
  for (size_t i = 0; i < tasks.size(); ++i) {
    if (!errors[i].empty())
      throw std::runtime_error("evaluation of task " + std::to_string(i) + " (seed " + std::to_string(tasks[i].seed) +
                               ") failed: " + errors[i]);
  }
  return results;
}

}  // namespace naowalk::optimize
