#pragma once

// MPI batch evaluation (built only with NAOWALK_WITH_MPI; defines NAOWALK_HAVE_MPI).
// Rank 0 runs the optimiser; every batch is split over all ranks in static index blocks
// (rank r takes tasks [n r / P, n (r+1) / P)), each rank evaluates its block on its own
// thread pool, and the results are gathered to rank 0 in index order (MPI_Gatherv), so the
// outcome equals ThreadPoolBatchEvaluator's for the same tasks.

#include <memory>
#include <string>
#include <vector>

#include "tools/optimize/batch_evaluator.h"

namespace naowalk::optimize {

// Owns MPI_Init_thread / MPI_Finalize. Create exactly one, first thing in main().
// Throws std::runtime_error if MPI cannot be initialised.
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0;
  int size_ = 1;
};

// Collective over MPI_COMM_WORLD: construct it on every rank. Rank 0 calls EvaluateBatch
// (and destroying it there sends the stop message); the other ranks call ServeUntilStopped.
class MpiBatchEvaluator : public BatchEvaluator {
 public:
  // threads_per_rank as for ThreadPoolBatchEvaluator (0 = hardware).
  MpiBatchEvaluator(EvaluatorFactory factory, int threads_per_rank);
  ~MpiBatchEvaluator() override;
  MpiBatchEvaluator(const MpiBatchEvaluator&) = delete;
  MpiBatchEvaluator& operator=(const MpiBatchEvaluator&) = delete;

  bool is_root() const { return rank_ == 0; }

  // Rank 0 only (throws std::logic_error elsewhere). Throws std::runtime_error naming the
  // rank and task if any evaluation failed.
  std::vector<EvaluationResult> EvaluateBatch(const std::vector<EvaluationTask>& tasks) override;
  int Parallelism() const override;

  // Ranks other than 0: evaluate batches until rank 0 sends stop (throws std::logic_error
  // on rank 0).
  void ServeUntilStopped();

 private:
  // One collective round: broadcast the batch from rank 0, evaluate the local block,
  // gather to rank 0. Returns false when the stop message arrives.
  bool Round(const std::vector<EvaluationTask>* root_tasks, std::vector<EvaluationResult>* results);

  std::unique_ptr<ThreadPoolBatchEvaluator> local_;
  int rank_ = 0;
  int size_ = 1;
  bool stopped_ = false;
};

}  // namespace naowalk::optimize
