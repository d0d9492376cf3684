#include "tools/optimize/optimizer.h"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <system_error>

#include "tools/common/atomic_file.h"
#include "tools/optimize/rng.h"

namespace naowalk::optimize {
namespace {

namespace fs = std::filesystem;

// Redraws of an out-of-bounds CMA-ES sample before it is clipped.
constexpr int kCmaMaxResamples = 10;

std::string Hex(uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string FormatDouble(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// Folds x back into [lo, hi] by mirror reflection at the bounds.
double Reflect(double x, double lo, double hi) {
  const double range = hi - lo;
  if (!(range > 0.0) || !std::isfinite(x)) return lo;
  double t = std::fmod(x - lo, 2.0 * range);
  if (t < 0.0) t += 2.0 * range;
  const double v = t <= range ? lo + t : hi - (t - range);
  return std::min(std::max(v, lo), hi);
}

double Range(const ParameterBound& b) { return b.max - b.min; }

// Candidates of one generation, some of which (GA elites) already carry a fitness.
struct Proposal {
  std::vector<std::vector<double>> genomes;
  std::vector<bool> needs_eval;
  std::vector<double> fitness;
  std::vector<std::vector<double>> metrics;
  // CMA-ES: the (repaired) normalised steps y_k = (x_k - m) / sigma.
  std::vector<Eigen::VectorXd> cma_y;
};

void AddCandidate(Proposal* p, std::vector<double> genome) {
  p->genomes.push_back(std::move(genome));
  p->needs_eval.push_back(true);
  p->fitness.push_back(0.0);
  p->metrics.emplace_back();
}

// Indices sorted by fitness, ties by index, so ranking is total and deterministic.
std::vector<int> RankOrder(const std::vector<double>& fitness) {
  std::vector<int> order(fitness.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return fitness[a] < fitness[b]; });
  return order;
}

// ---- GA ----

void GaMutate(const OptimizerConfig& c, Rng& rng, std::vector<double>* genome) {
  for (size_t i = 0; i < genome->size(); ++i) {
    const ParameterBound& b = c.bounds[i];
    if (rng.Uniform01() < c.mutation_rate) {
      const double step = c.mutation_sigma_fraction * Range(b) * rng.Normal();
      (*genome)[i] = Reflect((*genome)[i] + step, b.min, b.max);
    }
  }
}

Proposal GaInitial(const OptimizerConfig& c, Rng& rng) {
  Proposal p;
  for (int k = 0; k < c.population; ++k) {
    std::vector<double> g(c.bounds.size());
    for (size_t i = 0; i < g.size(); ++i) {
      const ParameterBound& b = c.bounds[i];
      if (c.initial_guess.empty()) {
        g[i] = std::min(b.min + rng.Uniform01() * Range(b), b.max);
      } else if (k == 0) {
        g[i] = c.initial_guess[i];
      } else {
        const double step = c.mutation_sigma_fraction * Range(b) * rng.Normal();
        g[i] = Reflect(c.initial_guess[i] + step, b.min, b.max);
      }
    }
    AddCandidate(&p, std::move(g));
  }
  return p;
}

int GaTournament(const OptimizerConfig& c, Rng& rng, const std::vector<double>& fitness) {
  int winner = -1;
  for (int t = 0; t < c.tournament_size; ++t) {
    const int k = static_cast<int>(rng.UniformInt(fitness.size()));
    if (winner < 0 || fitness[k] < fitness[winner] || (fitness[k] == fitness[winner] && k < winner))
      winner = k;
  }
  return winner;
}

Proposal GaBreed(const OptimizerConfig& c, Rng& rng, const OptimizerState& s) {
  Proposal p;
  const std::vector<int> order = RankOrder(s.fitness);
  for (int e = 0; e < c.elite_count; ++e) {
    const int k = order[e];
    p.genomes.push_back(s.population[k]);
    p.needs_eval.push_back(c.reevaluate_elites);
    p.fitness.push_back(s.fitness[k]);
    p.metrics.push_back(s.metrics[k]);
  }
  while (static_cast<int>(p.genomes.size()) < c.population) {
    std::vector<double> c1 = s.population[GaTournament(c, rng, s.fitness)];
    std::vector<double> c2 = s.population[GaTournament(c, rng, s.fitness)];
    // BLX-alpha: each child gene uniform in [lo - alpha d, hi + alpha d].
    if (rng.Uniform01() < c.crossover_rate) {
      for (size_t i = 0; i < c1.size(); ++i) {
        const ParameterBound& b = c.bounds[i];
        const double lo = std::min(c1[i], c2[i]);
        const double d = std::max(c1[i], c2[i]) - lo;
        const double start = lo - c.blend_alpha * d;
        const double width = d * (1.0 + 2.0 * c.blend_alpha);
        const double u1 = rng.Uniform01();
        const double u2 = rng.Uniform01();
        c1[i] = Reflect(start + u1 * width, b.min, b.max);
        c2[i] = Reflect(start + u2 * width, b.min, b.max);
      }
    }
    GaMutate(c, rng, &c1);
    GaMutate(c, rng, &c2);
    AddCandidate(&p, std::move(c1));
    if (static_cast<int>(p.genomes.size()) < c.population) AddCandidate(&p, std::move(c2));
  }
  return p;
}

// ---- CMA-ES (Hansen 2016, Table 1 defaults and eqs. (39)-(47)) ----

struct CmaConstants {
  int n = 0, lambda = 0, mu = 0;
  Eigen::VectorXd w;  // positive recombination weights, sum 1
  double mu_eff = 0, c_sigma = 0, d_sigma = 0, c_c = 0, c_1 = 0, c_mu = 0, chi_n = 0;
};

CmaConstants MakeCmaConstants(const OptimizerConfig& c) {
  CmaConstants k;
  k.n = static_cast<int>(c.bounds.size());
  k.lambda = c.population;
  k.mu = std::max(1, k.lambda / 2);
  k.w.resize(k.mu);
  for (int i = 0; i < k.mu; ++i) k.w[i] = std::log((k.lambda + 1) / 2.0) - std::log(i + 1.0);
  if (k.w.minCoeff() <= 0.0) k.w.setOnes();  // lambda = 2: equal weights
  k.w /= k.w.sum();
  k.mu_eff = 1.0 / k.w.squaredNorm();
  const double n = k.n;
  k.c_sigma = (k.mu_eff + 2.0) / (n + k.mu_eff + 5.0);
  k.d_sigma = 1.0 + 2.0 * std::max(0.0, std::sqrt((k.mu_eff - 1.0) / (n + 1.0)) - 1.0) + k.c_sigma;
  k.c_c = (4.0 + k.mu_eff / n) / (n + 4.0 + 2.0 * k.mu_eff / n);
  k.c_1 = 2.0 / ((n + 1.3) * (n + 1.3) + k.mu_eff);
  k.c_mu = std::min(1.0 - k.c_1,
                    2.0 * (k.mu_eff - 2.0 + 1.0 / k.mu_eff) / ((n + 2.0) * (n + 2.0) + k.mu_eff));
  k.chi_n = std::sqrt(n) * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));
  return k;
}

Eigen::VectorXd ToEigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
std::vector<double> FromEigen(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

double Normalise(const ParameterBound& b, double v) {
  return Range(b) > 0.0 ? (v - b.min) / Range(b) : 0.5;
}

void CmaInit(const OptimizerConfig& c, CmaState* s) {
  const size_t n = c.bounds.size();
  s->mean.assign(n, 0.5);
  if (!c.initial_guess.empty())
    for (size_t i = 0; i < n; ++i) s->mean[i] = Normalise(c.bounds[i], c.initial_guess[i]);
  s->sigma = c.initial_sigma_fraction;
  s->C.assign(n * n, 0.0);
  for (size_t i = 0; i < n; ++i) s->C[i * n + i] = 1.0;
  s->p_c.assign(n, 0.0);
  s->p_sigma.assign(n, 0.0);
}

// C = B D^2 B^T, eigenvalues floored so D stays invertible.
void CmaEigen(const CmaState& s, int n, Eigen::MatrixXd* B, Eigen::VectorXd* D) {
  const Eigen::MatrixXd C = Eigen::Map<const Eigen::MatrixXd>(s.C.data(), n, n);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C);
  *B = eig.eigenvectors();
  *D = eig.eigenvalues().cwiseMax(1e-20).cwiseSqrt();
}

Proposal CmaSample(const OptimizerConfig& c, Rng& rng, const CmaState& s) {
  const int n = static_cast<int>(c.bounds.size());
  Eigen::MatrixXd B;
  Eigen::VectorXd D;
  CmaEigen(s, n, &B, &D);
  const Eigen::VectorXd m = ToEigen(s.mean);
  Proposal p;
  for (int k = 0; k < c.population; ++k) {
    Eigen::VectorXd x(n);
    for (int attempt = 0; attempt <= kCmaMaxResamples; ++attempt) {
      Eigen::VectorXd z(n);
      for (int i = 0; i < n; ++i) z[i] = rng.Normal();
      x = m + s.sigma * (B * D.asDiagonal() * z);
      if (x.minCoeff() >= 0.0 && x.maxCoeff() <= 1.0) break;
    }
    x = x.cwiseMax(0.0).cwiseMin(1.0);
    p.cma_y.push_back((x - m) / s.sigma);
    std::vector<double> g(n);
    for (int i = 0; i < n; ++i) {
      const ParameterBound& b = c.bounds[i];
      g[i] = std::min(b.min + x[i] * Range(b), b.max);
    }
    AddCandidate(&p, std::move(g));
  }
  return p;
}

void CmaUpdate(const OptimizerConfig& c, const Proposal& p, int generation, CmaState* s) {
  const CmaConstants k = MakeCmaConstants(c);
  const int n = k.n;
  Eigen::MatrixXd B;
  Eigen::VectorXd D;
  CmaEigen(*s, n, &B, &D);
  const std::vector<int> order = RankOrder(p.fitness);
  // Weighted mean step <y>_w and new mean, eq. (41) with c_m = 1.
  Eigen::VectorXd y_w = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < k.mu; ++i) y_w += k.w[i] * p.cma_y[order[i]];
  Eigen::VectorXd m = ToEigen(s->mean) + s->sigma * y_w;
  // Step-size path, eq. (43): C^{-1/2} = B D^{-1} B^T.
  const Eigen::MatrixXd C_inv_sqrt = B * D.cwiseInverse().asDiagonal() * B.transpose();
  Eigen::VectorXd p_sigma = (1.0 - k.c_sigma) * ToEigen(s->p_sigma) +
                            std::sqrt(k.c_sigma * (2.0 - k.c_sigma) * k.mu_eff) * (C_inv_sqrt * y_w);
  // Covariance path with the h_sigma stall, eqs. (45) and the h_sigma definition.
  const double norm_ps = p_sigma.norm();
  const double decay = 1.0 - std::pow(1.0 - k.c_sigma, 2.0 * (generation + 1));
  const bool h_sigma = norm_ps / std::sqrt(decay) < (1.4 + 2.0 / (n + 1.0)) * k.chi_n;
  Eigen::VectorXd p_c = (1.0 - k.c_c) * ToEigen(s->p_c);
  if (h_sigma) p_c += std::sqrt(k.c_c * (2.0 - k.c_c) * k.mu_eff) * y_w;
  // Rank-one plus rank-mu update, eq. (47) with positive weights (sum w = 1).
  const double delta_h = h_sigma ? 0.0 : k.c_c * (2.0 - k.c_c);
  Eigen::MatrixXd C = Eigen::Map<const Eigen::MatrixXd>(s->C.data(), n, n);
  Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < k.mu; ++i) {
    const Eigen::VectorXd& y = p.cma_y[order[i]];
    rank_mu += k.w[i] * y * y.transpose();
  }
  C = (1.0 + k.c_1 * delta_h - k.c_1 - k.c_mu) * C + k.c_1 * p_c * p_c.transpose() + k.c_mu * rank_mu;
  C = 0.5 * (C + C.transpose());
  // Step size, eq. (44).
  const double sigma = s->sigma * std::exp(k.c_sigma / k.d_sigma * (norm_ps / k.chi_n - 1.0));
  s->mean = FromEigen(m);
  s->p_sigma = FromEigen(p_sigma);
  s->p_c = FromEigen(p_c);
  s->C.assign(C.data(), C.data() + C.size());
  s->sigma = std::min(sigma, 10.0);  // beyond 10x the box the search is meaningless
}

// ---- Run bookkeeping ----

void CheckShape(const OptimizerConfig& c, const OptimizerState& s, const std::string& where) {
  const size_t n = c.bounds.size();
  bool ok = s.population.size() == static_cast<size_t>(c.population) &&
            s.fitness.size() == s.population.size() && s.metrics.size() == s.population.size() &&
            s.generations_done >= 1 && s.history.size() == static_cast<size_t>(s.generations_done);
  for (const auto& g : s.population) ok = ok && g.size() == n;
  if (c.algorithm == Algorithm::kCmaEs)
    ok = ok && s.cma.mean.size() == n && s.cma.C.size() == n * n && s.cma.p_c.size() == n &&
         s.cma.p_sigma.size() == n;
  if (!ok)
    throw std::runtime_error(where + ": expected a state of " + std::to_string(c.population) +
                             " candidates of " + std::to_string(n) +
                             " parameters, got a checkpoint of another shape (corrupt)");
}

// Per metric over the candidates: the median (mean of the two middle values for an even
// count; NaN sorts last) and the mean, summed in candidate order.
void MetricStatistics(const std::vector<std::vector<double>>& metrics, std::vector<double>* median,
                      std::vector<double>* mean) {
  const size_t count = metrics.empty() ? 0 : metrics.front().size();
  median->assign(count, 0.0);
  mean->assign(count, 0.0);
  std::vector<double> values(metrics.size());
  for (size_t m = 0; m < count; ++m) {
    double sum = 0.0;
    for (size_t k = 0; k < metrics.size(); ++k) {
      values[k] = metrics[k][m];
      sum += values[k];
    }
    (*mean)[m] = sum / static_cast<double>(values.size());
    std::sort(values.begin(), values.end(), [](double a, double b) { return a < b || (!std::isnan(a) && std::isnan(b)); });
    const size_t h = values.size() / 2;
    (*median)[m] = values.size() % 2 ? values[h] : 0.5 * (values[h - 1] + values[h]);
  }
}

}  // namespace

std::string HistoryCsvHeader(const OptimizerConfig& config, const std::vector<std::string>& metric_names) {
  std::string h = "generation,best,mean,worst,evaluations";
  for (const auto& b : config.bounds) h += "," + b.name;
  for (const char* stat : {"best.", "median.", "mean."})
    for (const std::string& name : metric_names) h += "," + (stat + name);
  return h;
}

std::string HistoryCsv(const OptimizerConfig& config, const std::vector<HistoryRow>& rows,
                       const std::vector<std::string>& metric_names) {
  std::string out = HistoryCsvHeader(config, metric_names) + "\n";
  for (const HistoryRow& r : rows) {
    out += std::to_string(r.generation) + "," + FormatDouble(r.best) + "," + FormatDouble(r.mean) +
           "," + FormatDouble(r.worst) + "," + std::to_string(r.evaluations);
    for (double v : r.best_genome) out += "," + FormatDouble(v);
    for (const std::vector<double>* stat : {&r.best_metrics, &r.median_metrics, &r.mean_metrics})
      for (size_t m = 0; m < metric_names.size(); ++m)
        out += "," + (m < stat->size() ? FormatDouble((*stat)[m]) : std::string());
    out += "\n";
  }
  return out;
}

Optimizer::Optimizer(OptimizerConfig config, BatchEvaluator& evaluator)
    : config_(std::move(config)), evaluator_(evaluator) {
  ValidateOptimizerConfig(config_, {});
}

Optimizer::~Optimizer() = default;

RunResult Optimizer::Run(const RunOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  const OptimizerConfig& c = config_;
  const uint64_t fingerprint = ConfigFingerprint(c);
  const std::string dir = options.out_dir;
  const std::string checkpoint_path = dir + "/checkpoint.bin";
  const std::string history_path = dir + "/history.csv";

  // Check the output directory and load any checkpoint before evaluating anything.
  OptimizerState state;
  if (dir.empty()) {
    if (options.resume) throw std::runtime_error("optimizer: resume: expected an out_dir, got none");
  } else {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
      throw std::runtime_error(dir + ": cannot create output directory: " +
                               (ec ? ec.message() : std::string("not a directory")));
    common::RemoveStaleTemporaries(dir);  // a run killed mid-write leaves "<file>.tmp.<pid>"
    if (options.resume) {
      if (!fs::exists(checkpoint_path))
        throw std::runtime_error(checkpoint_path +
                                 ": cannot resume: no checkpoint (run without resume to start)");
      state = DecodeCheckpoint(common::ReadFile(checkpoint_path), checkpoint_path);
      if (state.fingerprint != fingerprint)
        throw std::runtime_error(checkpoint_path + ": checkpoint is from another configuration (fingerprint " +
                                 Hex(state.fingerprint) + ", expected " + Hex(fingerprint) + ")");
      CheckShape(c, state, checkpoint_path);
    } else if (fs::exists(checkpoint_path) || fs::exists(history_path)) {
      throw std::runtime_error(dir + ": already holds results (checkpoint.bin or history.csv); pass "
                               "resume to continue that run or choose another directory");
    }
    common::WriteFileAtomically(dir + "/config.yaml", ToYaml(c));
    if (options.resume) common::WriteFileAtomically(history_path, HistoryCsv(c, state.history, options.metric_names));
  }

  Rng rng(c.seed);
  if (options.resume) {
    rng.LoadState(state.rng_state);
  } else {
    state.fingerprint = fingerprint;
    if (c.algorithm == Algorithm::kCmaEs) CmaInit(c, &state.cma);
  }

  const int reps = c.evaluations_per_candidate;
  const int first_generation = state.generations_done;
  int64_t session_evaluations = 0;
  size_t metric_count = state.has_best ? state.best_metrics.size() : std::numeric_limits<size_t>::max();
  while (state.generations_done < c.generations) {
    const int g = state.generations_done;
    // Propose this generation's candidates.
    Proposal p;
    if (c.algorithm == Algorithm::kGa)
      p = g == 0 ? GaInitial(c, rng) : GaBreed(c, rng, state);
    else
      p = CmaSample(c, rng, state.cma);

    // Evaluate every repetition of every new candidate as one batch.
    std::vector<EvaluationTask> tasks;
    std::vector<int> task_candidate;
    for (int k = 0; k < c.population; ++k) {
      if (!p.needs_eval[k]) continue;
      for (int r = 0; r < reps; ++r) {
        tasks.push_back({p.genomes[k], EvaluationSeed(c.seed, g, k, r)});
        task_candidate.push_back(k);
      }
    }
    const std::vector<EvaluationResult> results = evaluator_.EvaluateBatch(tasks);
    if (results.size() != tasks.size())
      throw std::runtime_error("optimizer: batch evaluator: expected " + std::to_string(tasks.size()) +
                               " results, got " + std::to_string(results.size()));

    // Mean over repetitions, summed in repetition order.
    for (size_t t = 0; t < tasks.size(); t += reps) {
      const int k = task_candidate[t];
      double sum = 0.0;
      std::vector<double> metric_sum;
      for (int r = 0; r < reps; ++r) {
        const EvaluationResult& res = results[t + r];
        if (metric_count == std::numeric_limits<size_t>::max()) metric_count = res.metrics.size();
        if (res.metrics.size() != metric_count)
          throw std::runtime_error("optimizer: evaluator: expected " + std::to_string(metric_count) +
                                   " metrics per evaluation, got " + std::to_string(res.metrics.size()));
        sum += std::isnan(res.fitness) ? std::numeric_limits<double>::infinity() : res.fitness;
        metric_sum.resize(metric_count, 0.0);
        for (size_t m = 0; m < metric_count; ++m) metric_sum[m] += res.metrics[m];
      }
      for (double& m : metric_sum) m /= reps;
      p.fitness[k] = sum / reps;
      p.metrics[k] = std::move(metric_sum);
    }
    if (!options.metric_names.empty() && options.metric_names.size() != metric_count)
      throw std::runtime_error("optimizer: metric_names: expected " + std::to_string(metric_count) +
                               " names, one per metric of the evaluator, got " +
                               std::to_string(options.metric_names.size()));
    state.evaluations += static_cast<int64_t>(tasks.size());
    session_evaluations += static_cast<int64_t>(tasks.size());

    if (c.algorithm == Algorithm::kCmaEs) CmaUpdate(c, p, g, &state.cma);
    state.population = p.genomes;
    state.fitness = p.fitness;
    state.metrics = p.metrics;

    // Generation statistics and best so far.
    HistoryRow row;
    row.generation = g;
    const std::vector<int> order = RankOrder(state.fitness);
    row.best = state.fitness[order.front()];
    row.worst = state.fitness[order.back()];
    double sum = 0.0;
    for (double f : state.fitness) sum += f;
    row.mean = sum / c.population;
    row.evaluations = state.evaluations;
    row.best_genome = state.population[order.front()];
    row.best_metrics = state.metrics[order.front()];
    MetricStatistics(state.metrics, &row.median_metrics, &row.mean_metrics);
    if (!state.has_best || row.best < state.best_fitness) {
      state.has_best = true;
      state.best_fitness = row.best;
      state.best_genome = row.best_genome;
      state.best_metrics = state.metrics[order.front()];
    }
    state.history.push_back(row);
    state.generations_done = g + 1;
    state.rng_state = rng.SaveState();

    // Checkpoint first, then history: a history line implies its checkpoint is on disk.
    if (!dir.empty()) {
      try {
        common::WriteFileAtomically(checkpoint_path, EncodeCheckpoint(state));
      } catch (const std::runtime_error& e) {
        // The previous checkpoint is intact (atomic write): only this generation is lost.
        throw std::runtime_error(std::string(e.what()) + "; generation " + std::to_string(g + 1) + " was not saved (" +
                                 (g == 0 ? std::string("no checkpoint exists yet); fix the cause and rerun")
                                         : "the checkpoint still holds generation " + std::to_string(g) +
                                               "); fix the cause and rerun with resume"));
      }
      try {
        common::WriteFileAtomically(history_path, HistoryCsv(c, state.history, options.metric_names));
      } catch (const std::runtime_error& e) {
        throw std::runtime_error(std::string(e.what()) + "; the checkpoint holds generation " + std::to_string(g + 1) +
                                 ", and resume rewrites history.csv from it");
      }
    }

    if (options.on_generation) {
      const double elapsed = std::chrono::duration<double>(Clock::now() - t_start).count();
      GenerationReport report;
      report.generation = g;
      report.best = row.best;
      report.mean = row.mean;
      report.worst = row.worst;
      report.best_genome = row.best_genome;
      report.evaluations_done = state.evaluations;
      report.evals_per_second = elapsed > 0.0 ? session_evaluations / elapsed : 0.0;
      const int done_here = state.generations_done - first_generation;
      report.eta_s = elapsed / done_here * (c.generations - state.generations_done);
      options.on_generation(report);
    }
  }

  RunResult result;
  result.best_genome = state.best_genome;
  result.best_fitness = state.best_fitness;
  result.best_metrics = state.best_metrics;
  result.evaluations = state.evaluations;
  result.wall_time_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  result.generations_done = state.generations_done;
  return result;
}

}  // namespace naowalk::optimize
