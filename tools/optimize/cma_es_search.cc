// CMA-ES (Hansen 2016, "The CMA Evolution Strategy: A Tutorial", Table 1 defaults and eqs.
// (39)-(47)) behind the ask/tell interface, with optional uncertainty handling (UH-CMA-ES,
// Hansen et al. 2009): some candidates are measured twice, the rank changes this causes
// measure the noise, and noise that dominates the ranking raises the evaluations per candidate
// and the step size.

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

#include "tools/optimize/search_internal.h"

namespace naowalk::optimize::internal {
namespace {

// Redraws of an out-of-bounds sample before it is clipped.
constexpr int kMaxResamples = 10;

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
  k.c_mu = std::min(1.0 - k.c_1, 2.0 * (k.mu_eff - 2.0 + 1.0 / k.mu_eff) / ((n + 2.0) * (n + 2.0) + k.mu_eff));
  k.chi_n = std::sqrt(n) * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));
  return k;
}

Eigen::VectorXd ToEigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
std::vector<double> FromEigen(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

double Normalise(const ParameterBound& b, double v) { return Range(b) > 0.0 ? (v - b.min) / Range(b) : 0.5; }

// C = B D^2 B^T, eigenvalues floored so D stays invertible.
void CmaEigen(const CmaState& s, int n, Eigen::MatrixXd* B, Eigen::VectorXd* D) {
  const Eigen::MatrixXd C = Eigen::Map<const Eigen::MatrixXd>(s.C.data(), n, n);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C);
  *B = eig.eigenvectors();
  *D = eig.eigenvalues().cwiseMax(1e-20).cwiseSqrt();
}

int RoundToInt(double x) { return static_cast<int>(std::floor(x + 0.5)); }

class CmaEsSearch : public Search {
 public:
  CmaEsSearch(const OptimizerConfig& config, OptimizerState& state, Rng& rng) : c_(config), state_(state), rng_(rng) {
    if (state_.generations_done == 0) Init();
  }

  // lambda samples x = m + sigma B D z in [0, 1]^n (redrawn up to kMaxResamples times, then
  // clipped; the repaired step enters the update). With noise handling the first
  // lambda_reev candidates are evaluated twice as often: two measurements of equal size.
  GenerationRequest Ask() override {
    const int n = static_cast<int>(c_.bounds.size());
    const CmaState& s = state_.cma;
    Eigen::MatrixXd B;
    Eigen::VectorXd D;
    CmaEigen(s, n, &B, &D);
    const Eigen::VectorXd m = ToEigen(s.mean);
    request_ = {};
    y_.clear();
    for (int k = 0; k < c_.population; ++k) {
      Eigen::VectorXd x(n);
      for (int attempt = 0; attempt <= kMaxResamples; ++attempt) {
        Eigen::VectorXd z(n);
        for (int i = 0; i < n; ++i) z[i] = rng_.Normal();
        x = m + s.sigma * (B * D.asDiagonal() * z);
        if (x.minCoeff() >= 0.0 && x.maxCoeff() <= 1.0) break;
      }
      x = x.cwiseMax(0.0).cwiseMin(1.0);
      y_.push_back((x - m) / s.sigma);
      std::vector<double> g(n);
      for (int i = 0; i < n; ++i) {
        const ParameterBound& b = c_.bounds[i];
        g[i] = std::min(b.min + x[i] * Range(b), b.max);
      }
      request_.genomes.push_back(std::move(g));
    }
    repetitions_ = c_.evaluations_per_candidate;
    remeasured_ = 0;
    if (c_.cma_noise.enabled) {
      repetitions_ = RoundToInt(s.evaluations_per_candidate);
      // lambda_reev = floor(r lambda) plus one with probability of the fractional part.
      const double rate = c_.cma_noise.reevaluation_rate * c_.population;
      remeasured_ = static_cast<int>(std::floor(rate));
      if (rng_.Uniform01() < rate - std::floor(rate)) ++remeasured_;
      remeasured_ = std::min(remeasured_, c_.population);
    }
    for (int k = 0; k < c_.population; ++k)
      request_.evaluations.push_back(k < remeasured_ ? 2 * repetitions_ : repetitions_);
    return request_;
  }

  void Tell(const std::vector<std::vector<EvaluationResult>>& results) override {
    CheckResultsMatch(request_, results);
    const int lambda = c_.population;
    state_.population = request_.genomes;
    state_.fitness.assign(lambda, 0.0);
    state_.metrics.assign(lambda, {});
    if (remeasured_ > 0) MeasureNoise(results);
    for (int k = 0; k < lambda; ++k)
      MeanOfEvaluations(results[k], 0, results[k].size(), &state_.fitness[k], &state_.metrics[k]);
    Update(state_.generations_done);
    if (remeasured_ > 0) TreatNoise();
  }

 private:
  void Init() {
    const size_t n = c_.bounds.size();
    CmaState& s = state_.cma;
    s.mean.assign(n, 0.5);
    if (!c_.initial_guess.empty())
      for (size_t i = 0; i < n; ++i) s.mean[i] = Normalise(c_.bounds[i], c_.initial_guess[i]);
    s.sigma = c_.initial_sigma_fraction;
    s.C.assign(n * n, 0.0);
    for (size_t i = 0; i < n; ++i) s.C[i * n + i] = 1.0;
    s.p_c.assign(n, 0.0);
    s.p_sigma.assign(n, 0.0);
    s.noise_s_bar = 0.0;
    s.evaluations_per_candidate = c_.evaluations_per_candidate;
  }

  // The rank-change measure s of the two measurements, smoothed into s_bar (Hansen et al.
  // 2009, eqs. (2)-(5)).
  void MeasureNoise(const std::vector<std::vector<EvaluationResult>>& results) {
    std::vector<double> first(c_.population), second(remeasured_);
    std::vector<double> unused;
    for (int k = 0; k < c_.population; ++k) {
      MeanOfEvaluations(results[k], 0, repetitions_, &first[k], &unused);
      if (k < remeasured_) MeanOfEvaluations(results[k], repetitions_, repetitions_, &second[k], &unused);
    }
    const double s = RankChangeNoise(first, second, c_.cma_noise.theta);
    const double c_s = c_.cma_noise.cumulation;
    state_.cma.noise_s_bar = (1.0 - c_s) * state_.cma.noise_s_bar + c_s * s;
  }

  // Noise dominates (s_bar > 0): more evaluations per candidate and a larger step size, so
  // the search neither stalls nor converges on noise; otherwise evaluations fall back slowly.
  void TreatNoise() {
    const CmaNoiseHandling& h = c_.cma_noise;
    CmaState& s = state_.cma;
    const double alpha_sigma = h.sigma_factor > 0.0 ? h.sigma_factor : 1.0 + 2.0 / (c_.bounds.size() + 10.0);
    if (s.noise_s_bar > 0.0) {
      s.evaluations_per_candidate =
          std::min<double>(h.max_evaluations_per_candidate, s.evaluations_per_candidate * h.evaluation_factor);
      s.sigma = std::min(s.sigma * alpha_sigma, 10.0);
    } else {
      s.evaluations_per_candidate = std::max<double>(c_.evaluations_per_candidate,
                                                     s.evaluations_per_candidate / std::pow(h.evaluation_factor, 0.25));
    }
  }

  // Mean, evolution paths, covariance and step size from the ranked generation.
  void Update(int generation) {
    const CmaConstants k = MakeCmaConstants(c_);
    const int n = k.n;
    CmaState* s = &state_.cma;
    Eigen::MatrixXd B;
    Eigen::VectorXd D;
    CmaEigen(*s, n, &B, &D);
    const std::vector<int> order = RankOrder(state_.fitness);
    // Weighted mean step <y>_w and new mean, eq. (41) with c_m = 1.
    Eigen::VectorXd y_w = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < k.mu; ++i) y_w += k.w[i] * y_[order[i]];
    Eigen::VectorXd m = ToEigen(s->mean) + s->sigma * y_w;
    // Step-size path, eq. (43): C^{-1/2} = B D^{-1} B^T.
    const Eigen::MatrixXd C_inv_sqrt = B * D.cwiseInverse().asDiagonal() * B.transpose();
    Eigen::VectorXd p_sigma = (1.0 - k.c_sigma) * ToEigen(s->p_sigma) +
                              std::sqrt(k.c_sigma * (2.0 - k.c_sigma) * k.mu_eff) * (C_inv_sqrt * y_w);
    // Covariance path with the h_sigma stall, eq. (45) and the h_sigma definition.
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
      const Eigen::VectorXd& y = y_[order[i]];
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

  const OptimizerConfig& c_;
  OptimizerState& state_;
  Rng& rng_;
  GenerationRequest request_;
  std::vector<Eigen::VectorXd> y_;  // the (repaired) normalised steps (x_k - m) / sigma
  int repetitions_ = 1;             // evaluations of one measurement this generation
  int remeasured_ = 0;              // lambda_reev
};

}  // namespace

std::unique_ptr<Search> MakeCmaEsSearch(const OptimizerConfig& config, OptimizerState& state, Rng& rng) {
  return std::make_unique<CmaEsSearch>(config, state, rng);
}

}  // namespace naowalk::optimize::internal
