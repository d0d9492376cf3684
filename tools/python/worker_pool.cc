#include "tools/python/worker_pool.h"

#include <stdexcept>
#include <string>

namespace naowalk::envs {

WorkerPool::WorkerPool(int threads) {
  if (threads < 1)
    throw std::invalid_argument("naowalk: threads: expected an integer >= 1, got " + std::to_string(threads));
  for (int w = 1; w < threads; ++w) workers_.emplace_back([this, w] { WorkerLoop(w); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void WorkerPool::RunShare(int worker) {
  const int t = threads();
  const int begin = static_cast<int>(static_cast<long>(worker) * count_ / t);
  const int end = static_cast<int>(static_cast<long>(worker + 1) * count_ / t);
  for (int i = begin; i < end; ++i) job_->Run(i);
}

void WorkerPool::Run(IndexJob& job, int count) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &job;
    count_ = count;
    busy_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  start_cv_.notify_all();
  RunShare(0);
  std::unique_lock<std::mutex> lock(mutex_);
  done_cv_.wait(lock, [this] { return busy_ == 0; });
  job_ = nullptr;
}

void WorkerPool::WorkerLoop(int worker) {
  uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    RunShare(worker);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --busy_;
    }
    done_cv_.notify_one();
  }
}

}  // namespace naowalk::envs
