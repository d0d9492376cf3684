// n WalkEnvs stepped together on a WorkerPool, with Gymnasium's same-step auto-reset: an
// environment whose episode ends in Step() is reset at once (its next seed from its own seed
// stream); its last observation goes to final_observation and the batch's observation row
// holds the new episode's first. Environment i seeded with s behaves as WalkEnv seeded s + i,
// whatever the thread count.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tools/python/walk_env.h"
#include "tools/python/worker_pool.h"

namespace naowalk::envs {

// Caller-owned output rows of one batch step, each `count` long (times observation_size for
// the observations).
struct BatchOutput {
  float* observation = nullptr;
  double* reward = nullptr;
  bool* terminated = nullptr;
  bool* truncated = nullptr;
  // Rows of environments whose episode ended; others untouched.
  float* final_observation = nullptr;
  double* final_return = nullptr;  // that episode's return
  int* final_length = nullptr;     // its steps
  double* final_distance_x_m = nullptr;
};

class VectorWalkEnv {
 public:
  // Throws std::invalid_argument for count < 1 or threads < 1, and what WalkEnv throws.
  VectorWalkEnv(const EnvSpec& spec, int count, int threads);

  int count() const { return static_cast<int>(envs_.size()); }
  int threads() const { return pool_.threads(); }
  const WalkEnv& env(int i) const { return *envs_[i]; }

  // Resets every environment: i with seed + i, or (no seed) each stream's next seed.
  void Reset(std::optional<uint64_t> seed, float* observation);
  // Throws std::invalid_argument naming the environment and component of a non-finite action.
  void CheckActions(const float* actions) const;
  // One tick of every environment (actions: count x action_size, row-major). An environment
  // that ticks after its auto-reset starts its new episode. Allocates only when it resets one.
  void Step(const float* actions, const BatchOutput& out);

 private:
  class StepJob : public IndexJob {
   public:
    explicit StepJob(VectorWalkEnv& owner) : owner_(owner) {}
    void Run(int index) override;
    const float* actions = nullptr;
    const BatchOutput* out = nullptr;

   private:
    VectorWalkEnv& owner_;
  };
  class ResetJob : public IndexJob {
   public:
    explicit ResetJob(VectorWalkEnv& owner) : owner_(owner) {}
    void Run(int index) override;
    std::optional<uint64_t> seed;
    float* observation = nullptr;

   private:
    VectorWalkEnv& owner_;
  };

  // Throws the first (lowest index) error a job caught, then clears them all.
  void RethrowJobErrors();

  std::vector<std::unique_ptr<WalkEnv>> envs_;
  std::vector<std::string> job_errors_;  // per environment; empty = fine
  WorkerPool pool_;
  StepJob step_job_{*this};
  ResetJob reset_job_{*this};
};

}  // namespace naowalk::envs
