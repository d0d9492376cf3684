// The real-coded GA (optimizer.h describes it) behind the ask/tell interface.

#include <algorithm>

#include "tools/optimize/search_internal.h"

namespace naowalk::optimize::internal {
namespace {

void GaMutate(const OptimizerConfig& c, Rng& rng, std::vector<double>* genome) {
  for (size_t i = 0; i < genome->size(); ++i) {
    const ParameterBound& b = c.bounds[i];
    if (rng.Uniform01() < c.mutation_rate) {
      const double step = c.mutation_sigma_fraction * Range(b) * rng.Normal();
      (*genome)[i] = Reflect((*genome)[i] + step, b.min, b.max);
    }
  }
}

int GaTournament(const OptimizerConfig& c, Rng& rng, const std::vector<double>& fitness) {
  int winner = -1;
  for (int t = 0; t < c.tournament_size; ++t) {
    const int k = static_cast<int>(rng.UniformInt(fitness.size()));
    if (winner < 0 || fitness[k] < fitness[winner] || (fitness[k] == fitness[winner] && k < winner)) winner = k;
  }
  return winner;
}

class GaSearch : public Search {
 public:
  GaSearch(const OptimizerConfig& config, OptimizerState& state, Rng& rng) : c_(config), state_(state), rng_(rng) {}

  GenerationRequest Ask() override {
    request_ = {};
    kept_fitness_.clear();
    kept_metrics_.clear();
    if (state_.generations_done == 0)
      Initial();
    else
      Breed();
    return request_;
  }

  void Tell(const std::vector<std::vector<EvaluationResult>>& results) override {
    CheckResultsMatch(request_, results);
    state_.population = request_.genomes;
    state_.fitness = kept_fitness_;
    state_.metrics = kept_metrics_;
    for (size_t k = 0; k < results.size(); ++k)
      if (!results[k].empty())
        MeanOfEvaluations(results[k], 0, results[k].size(), &state_.fitness[k], &state_.metrics[k]);
  }

 private:
  void Add(std::vector<double> genome, int evaluations, double fitness = 0.0, std::vector<double> metrics = {}) {
    request_.genomes.push_back(std::move(genome));
    request_.evaluations.push_back(evaluations);
    kept_fitness_.push_back(fitness);
    kept_metrics_.push_back(std::move(metrics));
  }

  // Uniform in the bounds, or around the initial guess (candidate 0 is the guess itself).
  void Initial() {
    for (int k = 0; k < c_.population; ++k) {
      std::vector<double> g(c_.bounds.size());
      for (size_t i = 0; i < g.size(); ++i) {
        const ParameterBound& b = c_.bounds[i];
        if (c_.initial_guess.empty()) {
          g[i] = std::min(b.min + rng_.Uniform01() * Range(b), b.max);
        } else if (k == 0) {
          g[i] = c_.initial_guess[i];
        } else {
          const double step = c_.mutation_sigma_fraction * Range(b) * rng_.Normal();
          g[i] = Reflect(c_.initial_guess[i] + step, b.min, b.max);
        }
      }
      Add(std::move(g), c_.evaluations_per_candidate);
    }
  }

  // Elites, then children of tournament winners: BLX-alpha crossover and Gaussian mutation.
  void Breed() {
    const std::vector<int> order = RankOrder(state_.fitness);
    for (int e = 0; e < c_.elite_count; ++e) {
      const int k = order[e];
      Add(state_.population[k], c_.reevaluate_elites ? c_.evaluations_per_candidate : 0, state_.fitness[k],
          state_.metrics[k]);
    }
    while (static_cast<int>(request_.genomes.size()) < c_.population) {
      std::vector<double> c1 = state_.population[GaTournament(c_, rng_, state_.fitness)];
      std::vector<double> c2 = state_.population[GaTournament(c_, rng_, state_.fitness)];
      // BLX-alpha: each child gene uniform in [lo - alpha d, hi + alpha d].
      if (rng_.Uniform01() < c_.crossover_rate) {
        for (size_t i = 0; i < c1.size(); ++i) {
          const ParameterBound& b = c_.bounds[i];
          const double lo = std::min(c1[i], c2[i]);
          const double d = std::max(c1[i], c2[i]) - lo;
          const double start = lo - c_.blend_alpha * d;
          const double width = d * (1.0 + 2.0 * c_.blend_alpha);
          const double u1 = rng_.Uniform01();
          const double u2 = rng_.Uniform01();
          c1[i] = Reflect(start + u1 * width, b.min, b.max);
          c2[i] = Reflect(start + u2 * width, b.min, b.max);
        }
      }
      GaMutate(c_, rng_, &c1);
      GaMutate(c_, rng_, &c2);
      Add(std::move(c1), c_.evaluations_per_candidate);
      if (static_cast<int>(request_.genomes.size()) < c_.population) Add(std::move(c2), c_.evaluations_per_candidate);
    }
  }

  const OptimizerConfig& c_;
  OptimizerState& state_;
  Rng& rng_;
  GenerationRequest request_;
  std::vector<double> kept_fitness_;
  std::vector<std::vector<double>> kept_metrics_;
};

}  // namespace

std::unique_ptr<Search> MakeGaSearch(const OptimizerConfig& config, OptimizerState& state, Rng& rng) {
  return std::make_unique<GaSearch>(config, state, rng);
}

}  // namespace naowalk::optimize::internal
