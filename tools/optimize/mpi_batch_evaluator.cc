#include "tools/optimize/mpi_batch_evaluator.h"

#include <mpi.h>

#include <cstdint>
#include <stdexcept>

namespace naowalk::optimize {
namespace {

enum Command : uint64_t { kEvaluate = 1, kStop = 2 };

void Check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

}  // namespace

MpiSession::MpiSession(int* argc, char*** argv) {
  int provided = 0;
  Check(MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

MpiBatchEvaluator::MpiBatchEvaluator(EvaluatorFactory factory, int threads_per_rank)
    : local_(std::make_unique<ThreadPoolBatchEvaluator>(std::move(factory), threads_per_rank)) {
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiBatchEvaluator::~MpiBatchEvaluator() {
  if (rank_ == 0 && !stopped_) {
    uint64_t header[3] = {kStop, 0, 0};
    MPI_Bcast(header, 3, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  }
}

int MpiBatchEvaluator::Parallelism() const { return local_->Parallelism() * size_; }

std::vector<EvaluationResult> MpiBatchEvaluator::EvaluateBatch(const std::vector<EvaluationTask>& tasks) {
  if (rank_ != 0)
    throw std::logic_error("MpiBatchEvaluator::EvaluateBatch: expected rank 0, got rank " + std::to_string(rank_));
  std::vector<EvaluationResult> results;
  Round(&tasks, &results);
  return results;
}

void MpiBatchEvaluator::ServeUntilStopped() {
  if (rank_ == 0) throw std::logic_error("MpiBatchEvaluator::ServeUntilStopped: expected a rank other than 0, got 0");
  while (Round(nullptr, nullptr)) {
  }
}

bool MpiBatchEvaluator::Round(const std::vector<EvaluationTask>* root_tasks, std::vector<EvaluationResult>* results) {
  // Header: command, task count, genome length.
  uint64_t header[3] = {kEvaluate, 0, 0};
  if (rank_ == 0) {
    header[1] = root_tasks->size();
    header[2] = root_tasks->empty() ? 0 : root_tasks->front().genome.size();
    for (const auto& t : *root_tasks)
      if (t.genome.size() != header[2])
        throw std::invalid_argument("MpiBatchEvaluator: expected genomes of equal length, got " +
                                    std::to_string(t.genome.size()) + " and " + std::to_string(header[2]));
  }
  Check(MPI_Bcast(header, 3, MPI_UINT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast header");
  if (header[0] == kStop) {
    stopped_ = true;
    return false;
  }
  const size_t n = header[1];
  const size_t len = header[2];
  // Broadcast all genomes and seeds; each rank then takes its block.
  std::vector<double> genomes(n * len);
  std::vector<uint64_t> seeds(n);
  if (rank_ == 0) {
    for (size_t i = 0; i < n; ++i) {
      std::copy((*root_tasks)[i].genome.begin(), (*root_tasks)[i].genome.end(), genomes.begin() + i * len);
      seeds[i] = (*root_tasks)[i].seed;
    }
  }
  if (n > 0) {
    Check(MPI_Bcast(genomes.data(), static_cast<int>(n * len), MPI_DOUBLE, 0, MPI_COMM_WORLD), "MPI_Bcast genomes");
    Check(MPI_Bcast(seeds.data(), static_cast<int>(n), MPI_UINT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast seeds");
  }
  const size_t lo = n * rank_ / size_;
  const size_t hi = n * (rank_ + 1) / size_;
  std::vector<EvaluationTask> mine;
  for (size_t i = lo; i < hi; ++i)
    mine.push_back({std::vector<double>(genomes.begin() + i * len, genomes.begin() + (i + 1) * len), seeds[i]});

  // Pack: status (0 ok, 1 error); ok: per task fitness, metric count, metrics;
  // error: the message, one char per double.
  std::vector<double> packed{0.0};
  try {
    const std::vector<EvaluationResult> local = local_->EvaluateBatch(mine);
    for (const auto& r : local) {
      packed.push_back(r.fitness);
      packed.push_back(static_cast<double>(r.metrics.size()));
      packed.insert(packed.end(), r.metrics.begin(), r.metrics.end());
    }
  } catch (const std::exception& e) {
    const std::string message = "rank " + std::to_string(rank_) + " (tasks " + std::to_string(lo) + ".." +
                                std::to_string(hi) + "): " + e.what();
    packed.assign(1, 1.0);
    for (unsigned char ch : message) packed.push_back(ch);
  }
  int count = static_cast<int>(packed.size());
  std::vector<int> counts(size_), displs(size_);
  Check(MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather counts");
  std::vector<double> all;
  if (rank_ == 0) {
    int total = 0;
    for (int r = 0; r < size_; ++r) {
      displs[r] = total;
      total += counts[r];
    }
    all.resize(total);
  }
  Check(MPI_Gatherv(packed.data(), count, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, 0,
                    MPI_COMM_WORLD),
        "MPI_Gatherv results");
  if (rank_ != 0) return true;

  // Unpack in rank order, which is task index order.
  results->clear();
  std::string errors;
  for (int r = 0; r < size_; ++r) {
    const double* p = all.data() + displs[r];
    const double* end = p + counts[r];
    if (*p++ != 0.0) {
      std::string message;
      while (p < end) message.push_back(static_cast<char>(static_cast<unsigned char>(*p++)));
      if (errors.empty()) errors = message;
      continue;
    }
    while (p < end) {
      EvaluationResult res;
      res.fitness = *p++;
      const size_t m = static_cast<size_t>(*p++);
      res.metrics.assign(p, p + m);
      p += m;
      results->push_back(std::move(res));
    }
  }
  if (!errors.empty()) throw std::runtime_error("MPI evaluation failed on " + errors);
  return true;
}

}  // namespace naowalk::optimize
