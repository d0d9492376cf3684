#include "tools/optimize/optimizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <system_error>

#include "sim/format_double.h"
#include "tools/common/atomic_file.h"
#include "tools/optimize/rng.h"
#include "tools/optimize/search.h"
#include "tools/optimize/search_internal.h"

namespace naowalk::optimize {
namespace {

namespace fs = std::filesystem;

std::string Hex(uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// ---- Run bookkeeping ----

void CheckShape(const OptimizerConfig& c, const OptimizerState& s, const std::string& where) {
  const size_t n = c.bounds.size();
  bool ok = s.population.size() == static_cast<size_t>(c.population) && s.fitness.size() == s.population.size() &&
            s.metrics.size() == s.population.size() && s.generations_done >= 1 &&
            s.history.size() == static_cast<size_t>(s.generations_done);
  for (const auto& g : s.population) ok = ok && g.size() == n;
  if (c.algorithm == Algorithm::kCmaEs)
    ok = ok && s.cma.mean.size() == n && s.cma.C.size() == n * n && s.cma.p_c.size() == n && s.cma.p_sigma.size() == n;
  if (!ok)
    throw std::runtime_error(where + ": expected a state of " + std::to_string(c.population) + " candidates of " +
                             std::to_string(n) + " parameters, got a checkpoint of another shape (corrupt)");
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
    std::sort(values.begin(), values.end(),
              [](double a, double b) { return a < b || (!std::isnan(a) && std::isnan(b)); });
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
    out += std::to_string(r.generation) + "," + FormatDouble(r.best) + "," + FormatDouble(r.mean) + "," +
           FormatDouble(r.worst) + "," + std::to_string(r.evaluations);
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
      throw std::runtime_error(
          dir + ": cannot create output directory: " + (ec ? ec.message() : std::string("not a directory")));
    common::RemoveStaleTemporaries(dir);  // a run killed mid-write leaves "<file>.tmp.<pid>"
    if (options.resume) {
      if (!fs::exists(checkpoint_path))
        throw std::runtime_error(checkpoint_path + ": cannot resume: no checkpoint (run without --resume to start)");
      state = DecodeCheckpoint(common::ReadFile(checkpoint_path), checkpoint_path);
      if (state.fingerprint != fingerprint)
        throw std::runtime_error(checkpoint_path + ": checkpoint is from another configuration (fingerprint " +
                                 Hex(state.fingerprint) + ", expected " + Hex(fingerprint) + ")");
      CheckShape(c, state, checkpoint_path);
    } else if (fs::exists(checkpoint_path) || fs::exists(history_path)) {
      throw std::runtime_error(dir +
                               ": already holds results (checkpoint.bin or history.csv); pass "
                               "--resume to continue that run or choose another directory");
    }
    common::WriteFileAtomically(dir + "/config.yaml", ToYaml(c));
    if (options.resume) common::WriteFileAtomically(history_path, HistoryCsv(c, state.history, options.metric_names));
  }

  Rng rng(c.seed);
  if (options.resume) {
    rng.LoadState(state.rng_state);
  } else {
    state.fingerprint = fingerprint;
  }
  const std::unique_ptr<Search> search = MakeSearch(c, state, rng);

  const int first_generation = state.generations_done;
  int64_t session_evaluations = 0;
  size_t metric_count = state.has_best ? state.best_metrics.size() : std::numeric_limits<size_t>::max();
  while (state.generations_done < c.generations &&
         (c.evaluation_budget == 0 || state.evaluations < c.evaluation_budget)) {
    const int g = state.generations_done;
    const GenerationRequest request = search->Ask();

    // Evaluate every repetition of every candidate that needs it as one batch.
    std::vector<EvaluationTask> tasks;
    std::vector<int> task_candidate;
    for (size_t k = 0; k < request.genomes.size(); ++k) {
      for (int r = 0; r < request.evaluations[k]; ++r) {
        tasks.push_back({request.genomes[k], EvaluationSeed(c.seed, g, static_cast<int>(k), r)});
        task_candidate.push_back(static_cast<int>(k));
      }
    }
    const std::vector<EvaluationResult> results = evaluator_.EvaluateBatch(tasks);
    if (results.size() != tasks.size())
      throw std::runtime_error("optimizer: batch evaluator: expected " + std::to_string(tasks.size()) +
                               " results, got " + std::to_string(results.size()));
    std::vector<std::vector<EvaluationResult>> per_candidate(request.genomes.size());
    for (size_t t = 0; t < tasks.size(); ++t) {
      if (metric_count == std::numeric_limits<size_t>::max()) metric_count = results[t].metrics.size();
      if (results[t].metrics.size() != metric_count)
        throw std::runtime_error("optimizer: evaluator: expected " + std::to_string(metric_count) +
                                 " metrics per evaluation, got " + std::to_string(results[t].metrics.size()));
      per_candidate[task_candidate[t]].push_back(results[t]);
    }
    if (!options.metric_names.empty() && options.metric_names.size() != metric_count)
      throw std::runtime_error("optimizer: metric_names: expected " + std::to_string(metric_count) +
                               " names, one per metric of the evaluator, got " +
                               std::to_string(options.metric_names.size()));
    search->Tell(per_candidate);
    state.evaluations += static_cast<int64_t>(tasks.size());
    session_evaluations += static_cast<int64_t>(tasks.size());

    // Generation statistics and best so far.
    HistoryRow row;
    row.generation = g;
    const std::vector<int> order = internal::RankOrder(state.fitness);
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
                                               "); fix the cause and rerun with --resume"));
      }
      try {
        common::WriteFileAtomically(history_path, HistoryCsv(c, state.history, options.metric_names));
      } catch (const std::runtime_error& e) {
        throw std::runtime_error(std::string(e.what()) + "; the checkpoint holds generation " + std::to_string(g + 1) +
                                 ", and --resume rewrites history.csv from it");
      }
    }

    if (options.on_generation || options.stop_after) {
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
      if (c.evaluation_budget > 0 && session_evaluations > 0)
        report.eta_s = std::min(report.eta_s, elapsed / session_evaluations *
                                                  std::max<int64_t>(0, c.evaluation_budget - state.evaluations));
      if (options.on_generation) options.on_generation(report);
      if (options.stop_after && options.stop_after(report)) break;
    }
  }

  RunResult result;
  result.best_genome = state.best_genome;
  result.best_fitness = state.best_fitness;
  result.best_metrics = state.best_metrics;
  result.evaluations = state.evaluations;
  result.wall_time_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  result.generations_done = state.generations_done;
  result.history = state.history;
  return result;
}

}  // namespace naowalk::optimize
