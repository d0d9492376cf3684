// A fixed pool of threads that runs one job over indices [0, count): thread w (the caller is
// thread 0) takes the contiguous share [w * count / T, (w + 1) * count / T). Each index is run
// exactly once, so results written by index do not depend on the thread count.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace naowalk::envs {

class IndexJob {
 public:
  virtual ~IndexJob() = default;
  // Must not throw: the pool has nowhere to send an exception.
  virtual void Run(int index) = 0;
};

class WorkerPool {
 public:
  // threads >= 1 (the caller counts as one); throws std::invalid_argument otherwise.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Runs job.Run(i) for every i in [0, count) and returns when all are done. No allocation.
  // Not reentrant: one caller at a time.
  void Run(IndexJob& job, int count);
  int threads() const { return static_cast<int>(workers_.size()) + 1; }

 private:
  void RunShare(int worker);
  void WorkerLoop(int worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_cv_, done_cv_;
  // Guarded by mutex_.
  uint64_t generation_ = 0;
  int busy_ = 0;
  bool stop_ = false;
  IndexJob* job_ = nullptr;
  int count_ = 0;
};

}  // namespace naowalk::envs
