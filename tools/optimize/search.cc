#include "tools/optimize/search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "tools/optimize/search_internal.h"

namespace naowalk::optimize {
namespace internal {

double Reflect(double x, double lo, double hi) {
  const double range = hi - lo;
  if (!(range > 0.0) || !std::isfinite(x)) return lo;
  double t = std::fmod(x - lo, 2.0 * range);
  if (t < 0.0) t += 2.0 * range;
  const double v = t <= range ? lo + t : hi - (t - range);
  return std::min(std::max(v, lo), hi);
}

std::vector<int> RankOrder(const std::vector<double>& fitness) {
  std::vector<int> order(fitness.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return fitness[a] < fitness[b]; });
  return order;
}

void MeanOfEvaluations(const std::vector<EvaluationResult>& results, size_t first, size_t count, double* fitness,
                       std::vector<double>* metrics) {
  const size_t metric_count = results[first].metrics.size();
  double sum = 0.0;
  metrics->assign(metric_count, 0.0);
  for (size_t r = first; r < first + count; ++r) {
    sum += std::isnan(results[r].fitness) ? std::numeric_limits<double>::infinity() : results[r].fitness;
    for (size_t m = 0; m < metric_count; ++m) (*metrics)[m] += results[r].metrics[m];
  }
  for (double& m : *metrics) m /= static_cast<double>(count);
  *fitness = sum / static_cast<double>(count);
}

void CheckResultsMatch(const GenerationRequest& request, const std::vector<std::vector<EvaluationResult>>& results) {
  bool ok = results.size() == request.genomes.size();
  for (size_t k = 0; ok && k < results.size(); ++k)
    ok = results[k].size() == static_cast<size_t>(request.evaluations[k]);
  if (!ok)
    throw std::runtime_error("optimizer: tell: expected the results of the last ask (" +
                             std::to_string(request.genomes.size()) +
                             " candidates, each with its requested evaluations), got " +
                             std::to_string(results.size()) + " candidates or other counts");
}

}  // namespace internal

double RankChangeNoise(const std::vector<double>& fitness, const std::vector<double>& remeasured, double theta) {
  const int lambda = static_cast<int>(fitness.size());
  const int m = static_cast<int>(remeasured.size());
  if (m == 0 || m > lambda) return 0.0;
  // The 2 lambda values ranked together: the first measurements, the new ones, and the first
  // measurements of the candidates measured once (eq. (2)).
  std::vector<double> joint(fitness);
  joint.insert(joint.end(), remeasured.begin(), remeasured.end());
  joint.insert(joint.end(), fitness.begin() + m, fitness.end());
  const std::vector<int> order = internal::RankOrder(joint);
  std::vector<int> rank(joint.size());
  for (size_t r = 0; r < order.size(); ++r) rank[order[r]] = static_cast<int>(r) + 1;
  // Delta_lim(R): the theta*50 percentile of |j - R|, j = 1 .. 2 lambda - 1 (eq. (4)), with
  // linear interpolation between order statistics.
  auto limit = [&](double r) {
    std::vector<double> d;
    for (int j = 1; j <= 2 * lambda - 1; ++j) d.push_back(std::abs(j - r));
    std::sort(d.begin(), d.end());
    const double pos = theta * 0.5 * (d.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(pos));
    const size_t hi = std::min(lo + 1, d.size() - 1);
    return d[lo] + (pos - lo) * (d[hi] - d[lo]);
  };
  double s = 0.0;
  for (int i = 0; i < m; ++i) {
    const int r_old = rank[i], r_new = rank[lambda + i];
    const int diff = r_old - r_new;
    const int delta = std::abs(diff) - (diff != 0 ? 1 : 0);  // eq. (3): rank change without self
    s += 2.0 * delta - limit(r_new - (remeasured[i] > fitness[i] ? 1 : 0)) -
         limit(r_old - (fitness[i] > remeasured[i] ? 1 : 0));
  }
  return s / m;
}

std::unique_ptr<Search> MakeSearch(const OptimizerConfig& config, OptimizerState& state, Rng& rng) {
  return config.algorithm == Algorithm::kGa ? internal::MakeGaSearch(config, state, rng)
                                            : internal::MakeCmaEsSearch(config, state, rng);
}

}  // namespace naowalk::optimize
