#pragma once

// Helpers shared by the search algorithms (ga_search.cc, cma_es_search.cc); not installed.

#include <string>
#include <vector>

#include "tools/optimize/search.h"

namespace naowalk::optimize::internal {

// Folds x back into [lo, hi] by mirror reflection at the bounds.
double Reflect(double x, double lo, double hi);

inline double Range(const ParameterBound& b) { return b.max - b.min; }

// Indices sorted by fitness, ties by index, so ranking is total and deterministic.
std::vector<int> RankOrder(const std::vector<double>& fitness);

// Mean fitness (NaN counts as +inf) and mean metrics of results[first, first + count), summed
// in order.
void MeanOfEvaluations(const std::vector<EvaluationResult>& results, size_t first, size_t count, double* fitness,
                       std::vector<double>* metrics);

// Throws unless results has one entry per candidate, each of the requested size.
void CheckResultsMatch(const GenerationRequest& request, const std::vector<std::vector<EvaluationResult>>& results);

std::unique_ptr<Search> MakeGaSearch(const OptimizerConfig& config, OptimizerState& state, Rng& rng);
std::unique_ptr<Search> MakeCmaEsSearch(const OptimizerConfig& config, OptimizerState& state, Rng& rng);

}  // namespace naowalk::optimize::internal
