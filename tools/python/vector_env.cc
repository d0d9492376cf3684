#include "tools/python/vector_env.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace naowalk::envs {

VectorWalkEnv::VectorWalkEnv(const EnvSpec& spec, int count, int threads) : pool_(threads) {
  if (count < 1)
    throw std::invalid_argument("naowalk VectorEnv: n: expected an integer >= 1, got " + std::to_string(count));
  for (int i = 0; i < count; ++i) envs_.push_back(std::make_unique<WalkEnv>(spec));
  job_errors_.resize(count);
}

void VectorWalkEnv::RethrowJobErrors() {
  for (int i = 0; i < count(); ++i)
    if (!job_errors_[i].empty()) {
      const std::string message = "naowalk VectorEnv: environment " + std::to_string(i) + ": " + job_errors_[i];
      for (std::string& e : job_errors_) e.clear();
      throw std::runtime_error(message);
    }
}

// Resets build worlds, which may throw (an ODE error): the jobs keep the message for the
// caller's thread instead of letting it escape a worker.
void VectorWalkEnv::ResetJob::Run(int i) {
  const int size = owner_.envs_[i]->observation_size();
  try {
    owner_.envs_[i]->Reset(seed ? std::optional<uint64_t>(*seed + static_cast<uint64_t>(i)) : std::nullopt,
                           observation + static_cast<long>(i) * size);
  } catch (const std::exception& e) {
    owner_.job_errors_[i] = e.what();
  }
}

void VectorWalkEnv::Reset(std::optional<uint64_t> seed, float* observation) {
  reset_job_.seed = seed;
  reset_job_.observation = observation;
  pool_.Run(reset_job_, count());
  RethrowJobErrors();
}

void VectorWalkEnv::CheckActions(const float* actions) const {
  const int size = envs_[0]->action_size();
  for (int i = 0; i < count(); ++i) {
    try {
      envs_[i]->CheckAction(actions + static_cast<long>(i) * size);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("naowalk VectorEnv: environment " + std::to_string(i) + ": " + e.what());
    }
  }
}

void VectorWalkEnv::StepJob::Run(int i) {
  WalkEnv& env = *owner_.envs_[i];
  const long obs_row = static_cast<long>(i) * env.observation_size();
  float* obs = out->observation + obs_row;
  const StepResult r = env.Step(actions + static_cast<long>(i) * env.action_size(), obs);
  out->reward[i] = r.reward;
  out->terminated[i] = r.terminated;
  out->truncated[i] = r.truncated;
  if (r.terminated || r.truncated) {
    std::copy(obs, obs + env.observation_size(), out->final_observation + obs_row);
    out->final_return[i] = env.episode_return();
    out->final_length[i] = env.tick();
    out->final_distance_x_m[i] = env.distance_x_m();
    try {
      env.Reset(std::nullopt, obs);
    } catch (const std::exception& e) {
      owner_.job_errors_[i] = e.what();
    }
  }
}

void VectorWalkEnv::Step(const float* actions, const BatchOutput& out) {
  step_job_.actions = actions;
  step_job_.out = &out;
  pool_.Run(step_job_, count());
  RethrowJobErrors();
}

}  // namespace naowalk::envs
