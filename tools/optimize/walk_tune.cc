#include "tools/optimize/walk_tune.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "tools/common/atomic_file.h"
#include "tools/common/progress.h"
#include "tools/common/summary.h"
#include "tools/loop/policy_record.h"
#include "tools/loop/walk_params_file.h"
#include "tools/optimize/batch_evaluator.h"
#include "tools/optimize/optimizer.h"

namespace naowalk::tuning {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string Printf(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Printf(const char* format, ...) {
  char buf[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
}

// Walks per generation at most: every candidate's repetitions, and the re-evaluated elites.
int64_t MaxWalksPerGeneration(const optimize::OptimizerConfig& c) {
  int64_t candidates = c.population;
  if (c.algorithm == optimize::Algorithm::kGa && c.reevaluate_elites) candidates += c.elite_count;
  return candidates * c.evaluations_per_candidate;
}

// The pick walks its candidates and the start on the selection seeds; the validation walks the
// chosen set and, when it is not the start, the start too.
int64_t ReservedWalks(const TuneSettings& s) {
  return static_cast<int64_t>(s.selection_seeds) * (s.pick_candidates + 1) + 2 * s.validation_seeds;
}

}  // namespace

optimize::EvaluatorFactory MakeSeedScoreFactory(const WalkProblem& problem) {
  auto shared = std::make_shared<const WalkProblem>(problem);
  return [shared]() -> optimize::Evaluator {
    auto closed_loop = std::make_shared<loop::ClosedLoop>(shared->model, shared->world);
    return [shared, closed_loop](const std::vector<double>& genome, uint64_t seed) {
      const std::optional<loop::RunSummary> r = WalkGenome(*shared, *closed_loop, genome, seed);
      std::vector<double> metrics(kSeedMetricCount, 0.0);
      metrics[kSeedFell] = 1.0;
      if (!r) return optimize::EvaluationResult{kInvalidFitness, metrics};
      metrics[kSeedFell] = r->fell ? 1.0 : 0.0;
      metrics[kSeedProgressRate] = r->progress_rate;
      metrics[kSeedAbsDeviationY] = std::abs(r->deviation_y_m);
      return optimize::EvaluationResult{r->fitness, metrics};
    };
  };
}

namespace {

std::unique_ptr<optimize::BatchEvaluator> MakeEvaluator(const TuneSettings& s, optimize::EvaluatorFactory factory) {
  if (s.make_evaluator) return s.make_evaluator(std::move(factory));
  return std::make_unique<optimize::ThreadPoolBatchEvaluator>(std::move(factory), s.threads);
}

// Each genome over `seeds` consecutive seeds from `first_seed`, as one batch.
std::vector<SeedScore> Score(optimize::BatchEvaluator& evaluator, const std::vector<std::vector<double>>& genomes,
                             int seeds, uint64_t first_seed) {
  std::vector<optimize::EvaluationTask> tasks;
  for (const auto& g : genomes)
    for (int i = 0; i < seeds; ++i) tasks.push_back({g, first_seed + static_cast<uint64_t>(i)});
  const std::vector<optimize::EvaluationResult> results = evaluator.EvaluateBatch(tasks);
  std::vector<SeedScore> scores(genomes.size());
  for (size_t k = 0; k < genomes.size(); ++k) {
    SeedScore& s = scores[k];
    s.seeds = seeds;
    double sum = 0.0, deviation = 0.0;
    for (int i = 0; i < seeds; ++i) {
      const std::vector<double>& m = results[k * seeds + i].metrics;
      const double rate = m[kSeedProgressRate];
      s.falls += m[kSeedFell] > 0.5 ? 1 : 0;
      sum += rate;
      deviation += m[kSeedAbsDeviationY];
      s.min_progress_rate = i == 0 ? rate : std::min(s.min_progress_rate, rate);
    }
    s.mean_progress_rate = sum / seeds;
    s.mean_abs_deviation_y_m = deviation / seeds;
  }
  return scores;
}

// The whole of `text` as a number (std::from_chars: no sign of a locale, no trailing bytes).
template <typename T>
bool ParseWhole(const std::string& text, T& value) {
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, value);
  return r.ec == std::errc() && r.ptr == end;
}

std::string WallTimesCsv(const std::vector<double>& times) {
  std::string out = "generation,wall_s\n";
  for (size_t g = 0; g < times.size(); ++g) out += std::to_string(g) + "," + common::FormatDouble(times[g]) + "\n";
  return out;
}

std::string ObjectiveUnit(const loop::Scenario& scenario) {
  return scenario.objective.kind == loop::Objective::Kind::kTurn ? "rad/s" : "m/s";
}

}  // namespace

std::vector<double> ReadWallTimes(const std::string& path) {
  std::vector<double> times;
  if (!fs::exists(path)) return times;
  std::istringstream in(common::ReadFile(path));
  std::string line;
  std::getline(in, line);  // header
  for (int number = 2; std::getline(in, line); ++number) {
    const size_t comma = line.find(',');
    double seconds = 0.0;
    if (comma == std::string::npos || !ParseWhole(line.substr(comma + 1), seconds) || !(seconds >= 0.0))
      throw std::runtime_error(path + ":" + std::to_string(number) +
                               ": wall_s: expected \"GENERATION,SECONDS\" with a number of seconds >= 0, got " +
                               common::QuoteInput(line));
    times.push_back(seconds);
  }
  return times;
}

int ReadStopGeneration(const std::string& path) {
  std::string text = common::ReadFile(path);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  int generations = 0;
  if (!ParseWhole(text, generations) || generations < 1)
    throw std::runtime_error(path +
                             ":1: expected the generation count the time budget stopped at (a whole number "
                             ">= 1), got " +
                             common::QuoteInput(text));
  return generations;
}

optimize::OptimizerConfig DefaultTuneConfig(const std::string& configs_dir, const std::string& scenario_name,
                                            std::string* source) {
  const std::vector<std::string> names = GenomeNames();
  const std::string cma_path = configs_dir + "/cma_forward_plain.yaml";
  optimize::OptimizerConfig config = optimize::LoadOptimizerConfig(cma_path, names);
  std::string bounds_path = cma_path;
  bool mirrored = false;
  if (scenario_name != "forward") {
    const std::string prefix = "map-";
    if (scenario_name.rfind(prefix, 0) != 0)
      throw std::invalid_argument("no default search config for scenario " + scenario_name +
                                  " (defaults exist for forward and map-*): give --config");
    std::string dir = scenario_name.substr(prefix.size());
    std::replace(dir.begin(), dir.end(), '-', '_');
    for (const char* side : {"forward_right", "back_right", "right"}) {
      if (dir == side) {
        dir = std::string(side).replace(std::string(side).find("right"), 5, "left");
        mirrored = true;
        break;
      }
    }
    bounds_path = configs_dir + "/map/ga_" + dir + ".yaml";
    if (!fs::exists(bounds_path))
      throw std::invalid_argument("no default search config for scenario " + scenario_name + " (no " + bounds_path +
                                  "): give --config");
    config.bounds = optimize::LoadOptimizerConfig(bounds_path, names).bounds;
  }
  for (auto& b : config.bounds) {
    if (mirrored && (b.name == "step_y_m" || b.name == "step_theta_rad")) {
      const double min = b.min;
      b.min = -b.max;
      b.max = -min;
    }
  }
  config.initial_guess.clear();
  if (source)
    *source = cma_path + (bounds_path != cma_path ? " with the bounds of " + bounds_path : std::string()) +
              (mirrored ? " mirrored" : "");
  return config;
}

optimize::OptimizerConfig WithStart(optimize::OptimizerConfig config, const walk::WalkParams& start, int* clamped) {
  int n = 0;
  config.initial_guess.clear();
  for (const auto& b : config.bounds) {
    const double v = walk::GetParamByName(start, b.name).value_or(b.min);
    const double c = std::clamp(v, b.min, b.max);
    n += c != v ? 1 : 0;
    config.initial_guess.push_back(c);
  }
  if (clamped) *clamped = n;
  return config;
}

void CheckTuneSettings(const TuneSettings& s) {
  if ((s.budget_walks > 0) == (s.budget_s > 0.0))
    throw std::invalid_argument("expected exactly one of --budget-walks and --budget-s, got " +
                                std::string(s.budget_walks > 0 ? "both" : "neither"));
  for (const auto& [name, value] : {std::pair<const char*, int>{"--selection-seeds", s.selection_seeds},
                                    {"--validation-seeds", s.validation_seeds}})
    if (value < 1 || value > kMaxSeeds)
      throw std::invalid_argument(std::string(name) + ": expected an integer in [1, " + std::to_string(kMaxSeeds) +
                                  "], got " + std::to_string(value));
  if (s.pick_candidates < 1) throw std::invalid_argument("--pick-candidates: expected at least 1");
  if (s.config.algorithm == optimize::Algorithm::kCmaEs && s.config.cma_noise.enabled)
    throw std::invalid_argument(
        "--config: expected a config without cma_es.noise_handling (its walks per generation vary, so the budget "
        "could not be kept), got one with it");
  const int64_t per_generation = MaxWalksPerGeneration(s.config);
  const int64_t needed = per_generation + ReservedWalks(s);
  if (s.budget_walks > 0 && s.budget_walks < needed)
    throw std::invalid_argument("--budget-walks: expected at least " + std::to_string(needed) +
                                " walks (one generation of " + std::to_string(per_generation) + ", " +
                                std::to_string(s.selection_seeds) + " x (" + std::to_string(s.pick_candidates) +
                                " + the start) pick walks, 2 x " + std::to_string(s.validation_seeds) +
                                " validation walks), got " + std::to_string(s.budget_walks));
}

TuneResult Tune(const TuneSettings& s) {
  CheckTuneSettings(s);
  const auto t_start = Clock::now();
  const std::string dir = s.out_dir;
  const std::string search_dir = dir + "/search";
  const std::string name = s.problem.scenario.name;
  auto say = [&](const std::string& line) {
    if (s.progress) s.progress("[tune " + name + "] " + line);
  };
  // A directory that holds a run is refused before anything is written (the optimiser
  // refuses search/ too, but the report of an older run must not survive a failed start).
  if (!s.resume)
    for (const char* f : {"report.json", "walk.yaml", "search/checkpoint.bin", "search/history.csv"})
      if (fs::exists(dir + "/" + f))
        throw std::runtime_error(dir + ": already holds a tune run (" + f +
                                 "); pass --resume to continue it or choose another directory");

  // The search's plan: its walks, or its stop under a time budget.
  optimize::OptimizerConfig config = s.config;
  const int64_t per_generation = MaxWalksPerGeneration(config);
  const int64_t reserved = ReservedWalks(s);
  config.generations = 100000000;
  config.threads = s.threads;
  if (s.budget_walks > 0) {
    // The generation that reaches the budget ends the run: so it must fit in what is left.
    config.evaluation_budget = s.budget_walks - reserved - per_generation + 1;
  } else {
    config.evaluation_budget = 0;
  }
  const std::string wall_times_path = search_dir + "/wall_times.csv";
  const std::string stop_path = search_dir + "/time_budget_stop.txt";
  std::vector<double> wall_times = s.resume ? ReadWallTimes(wall_times_path) : std::vector<double>{};
  if (s.resume && s.budget_s > 0.0 && fs::exists(stop_path))
    config.generations = ReadStopGeneration(stop_path);  // the search had ended
  const double previous_wall_s = wall_times.empty() ? 0.0 : wall_times.back();

  // effective.yaml once the optimiser has accepted the directory, so a refused run leaves it as it was.
  bool effective_written = false;
  auto write_effective = [&]() {
    if (effective_written || s.effective_yaml.empty()) return;
    common::WriteFileAtomically(dir + "/effective.yaml", s.effective_yaml);
    effective_written = true;
  };
  optimize::RunResult search;
  double search_rate = 0.0;  // walks per second of this session's search
  {
    const std::unique_ptr<optimize::BatchEvaluator> evaluator = MakeEvaluator(s, MakeWalkEvaluatorFactory(s.problem));
    optimize::Optimizer optimizer(config, *evaluator);
    optimize::RunOptions options;
    options.out_dir = search_dir;
    options.resume = s.resume;
    options.metric_names = MetricNames();
    options.on_generation = [&](const optimize::GenerationReport& g) {
      write_effective();
      wall_times.resize(g.generation);
      wall_times.push_back(previous_wall_s + Since(t_start));
      common::WriteFileAtomically(wall_times_path, WallTimesCsv(wall_times));
      search_rate = g.evals_per_second;
      const double left_walks =
          (s.budget_walks > 0 ? std::max<int64_t>(0, config.evaluation_budget - g.evaluations_done) : 0) + reserved;
      const double eta =
          s.budget_s > 0.0 ? s.budget_s - wall_times.back() : (search_rate > 0 ? left_walks / search_rate : -1.0);
      say(Printf("search: %d generations, %lld walks, best fitness %.4f (of this generation), %.1f walks/s, ETA %s",
                 g.generation + 1, static_cast<long long>(g.evaluations_done), g.best, search_rate,
                 common::FormatDuration(eta).c_str()));
    };
    if (s.budget_s > 0.0)
      options.stop_after = [&](const optimize::GenerationReport& g) {
        const double rate = g.evals_per_second;
        const double left_s = rate > 0 ? (per_generation + reserved) / rate * kTimeHeadroom : 0.0;
        const bool stop = wall_times.back() + left_s > s.budget_s;
        if (stop) common::WriteFileAtomically(stop_path, std::to_string(g.generation + 1) + "\n");
        return stop;
      };
    search = optimizer.Run(options);
  }
  write_effective();
  const double search_wall_s = previous_wall_s + Since(t_start);
  if (search_rate <= 0.0 && search_wall_s > 0.0)
    search_rate = static_cast<double>(search.evaluations) / search_wall_s;  // a finished run resumed
  if (search.history.empty()) throw std::runtime_error(dir + ": the search ran no generation");

  // The pick's candidates: every k-th generation's best, counting back from the last.
  int candidates = s.pick_candidates;
  if (s.budget_s > 0.0 && search_rate > 0.0) {
    const double left_walks = (s.budget_s - search_wall_s) * search_rate / kTimeHeadroom;
    const int affordable = static_cast<int>((left_walks - 2 * s.validation_seeds) / s.selection_seeds) - 1;
    candidates = std::clamp(affordable, 1, s.pick_candidates);
  }
  const int generations = static_cast<int>(search.history.size());
  const int stride = std::max(1, (generations + candidates - 1) / candidates);
  std::vector<PickCandidate> picks;
  for (int g = generations - 1; g >= 0 && static_cast<int>(picks.size()) < candidates; g -= stride) {
    const optimize::HistoryRow& row = search.history[g];
    const bool seen =
        std::any_of(picks.begin(), picks.end(), [&](const PickCandidate& p) { return p.genome == row.best_genome; });
    if (seen) continue;  // a later generation with the same best stands for it
    PickCandidate p;
    p.generation = g;
    p.walks = row.evaluations;
    p.search_wall_s = g < static_cast<int>(wall_times.size()) ? wall_times[g] : -1.0;
    p.genome = row.best_genome;
    picks.push_back(p);
  }
  // The start itself (generation -1) is a candidate too, so that tune never returns less than it
  // was given.
  std::vector<double> start_genome;
  for (const std::string& gene : s.problem.gene_names)
    start_genome.push_back(walk::GetParamByName(s.problem.base_params, gene).value_or(0.0));
  if (std::none_of(picks.begin(), picks.end(), [&](const PickCandidate& p) { return p.genome == start_genome; })) {
    PickCandidate start;
    start.generation = -1;
    start.walks = 0;
    start.search_wall_s = 0.0;
    start.genome = start_genome;
    picks.push_back(start);
  }
  std::reverse(picks.begin(), picks.end());

  TuneResult result;
  const std::unique_ptr<optimize::BatchEvaluator> scorer_owner = MakeEvaluator(s, MakeSeedScoreFactory(s.problem));
  optimize::BatchEvaluator& scorer = *scorer_owner;
  say(Printf("pick: %zu candidates x %d selection seeds (%llu..)", picks.size(), s.selection_seeds,
             static_cast<unsigned long long>(kFirstSelectionSeed)));
  std::vector<std::vector<double>> genomes;
  for (const auto& p : picks) genomes.push_back(p.genome);
  const std::vector<SeedScore> selection = Score(scorer, genomes, s.selection_seeds, kFirstSelectionSeed);
  size_t chosen = 0;
  for (size_t k = 0; k < picks.size(); ++k) {
    picks[k].selection = selection[k];
    const SeedScore& a = selection[k];
    const SeedScore& b = selection[chosen];
    // Fewest falls, then the highest mean, then the latest generation (picks ascend).
    if (k > 0 && (a.falls < b.falls || (a.falls == b.falls && a.mean_progress_rate >= b.mean_progress_rate)))
      chosen = k;
    say(Printf("pick: generation %d: mean %.4f min %.4f %s, %d/%d falls", picks[k].generation, a.mean_progress_rate,
               a.min_progress_rate, ObjectiveUnit(s.problem.scenario).c_str(), a.falls, a.seeds));
  }
  // Validation: the chosen set and, if the search's, the start on the same fresh seeds; the
  // start stays unless the search's set falls less, or as often and is faster.
  say(Printf("validation: generation %d's best%s on %d fresh seeds (%llu..)", picks[chosen].generation,
             picks[chosen].genome == start_genome ? " (the start)" : " and the start", s.validation_seeds,
             static_cast<unsigned long long>(kFirstValidationSeed)));
  std::vector<std::vector<double>> validated = {picks[chosen].genome};
  if (picks[chosen].genome != start_genome) validated.push_back(start_genome);
  const std::vector<SeedScore> validation = Score(scorer, validated, s.validation_seeds, kFirstValidationSeed);
  result.start_validation = validation.back();
  const bool search_wins =
      validated.size() == 2 && (validation[0].falls < validation[1].falls ||
                                (validation[0].falls == validation[1].falls &&
                                 validation[0].mean_progress_rate > validation[1].mean_progress_rate));
  result.returned_start = !search_wins;
  result.genome = search_wins ? picks[chosen].genome : start_genome;
  result.picked_generation = search_wins ? picks[chosen].generation : -1;
  result.params = WithGenome(s.problem.base_params, s.problem.gene_names, result.genome);
  result.validation = search_wins ? validation[0] : result.start_validation;
  if (!search_wins) result.params = s.problem.base_params;  // the start exactly as given
  size_t start_index = 0;
  while (picks[start_index].genome != start_genome) ++start_index;
  const PickCandidate& returned = picks[search_wins ? chosen : start_index];
  result.candidates = picks;
  result.generations = generations;
  result.search_walks = search.evaluations;
  result.pick_walks = static_cast<int64_t>(picks.size()) * s.selection_seeds;
  result.validation_walks = static_cast<int64_t>(validated.size()) * s.validation_seeds;
  result.search_wall_time_s = search_wall_s;
  result.wall_time_s = previous_wall_s + Since(t_start);
  const SeedScore& v = result.validation;
  const std::string unit = ObjectiveUnit(s.problem.scenario);
  say(Printf("validated: mean %.4f min %.4f %s, %d/%d falls, %lld walks in %s", v.mean_progress_rate,
             v.min_progress_rate, unit.c_str(), v.falls, v.seeds,
             static_cast<long long>(result.search_walks + result.pick_walks + result.validation_walks),
             common::FormatDuration(result.wall_time_s).c_str()));

  // walk.yaml: the chosen set, headed by how it was made.
  std::string header = "# naowalk tune: " + s.command + "\n";
  header += result.returned_start
                ? Printf(
                      "# scenario %s; the start itself: none of the search's sets (generations 0..%d, %lld walks) "
                      "validated better than it\n",
                      name.c_str(), generations - 1, static_cast<long long>(result.search_walks))
                : Printf(
                      "# scenario %s; search generation %d's best (generations 0..%d, %lld walks), the most robust "
                      "of %zu with the start\n",
                      name.c_str(), result.picked_generation, generations - 1,
                      static_cast<long long>(result.search_walks), picks.size());
  header += Printf("# candidates on %d selection seeds (%llu..): mean %.4f %s, %d falls.\n", s.selection_seeds,
                   static_cast<unsigned long long>(kFirstSelectionSeed), returned.selection.mean_progress_rate,
                   unit.c_str(), returned.selection.falls);
  header +=
      Printf("# validated on %d fresh seeds (%llu..) with the search's noise: mean %.4f %s, min %.4f, %d falls.\n",
             v.seeds, static_cast<unsigned long long>(kFirstValidationSeed), v.mean_progress_rate, unit.c_str(),
             v.min_progress_rate, v.falls);
  common::WriteFileAtomically(dir + "/walk.yaml", header + loop::WalkParamsToYaml(result.params));

  // curve.csv: per candidate, and the best selected speed (no fall) so far against walks.
  std::string csv =
      "generation,walks,wall_s,selection_mean_progress_rate,selection_min_progress_rate,selection_falls,best_selected_"
      "progress_rate\n";
  double best_so_far = -std::numeric_limits<double>::infinity();
  for (const auto& p : picks) {
    if (p.selection.falls == 0) best_so_far = std::max(best_so_far, p.selection.mean_progress_rate);
    csv += std::to_string(p.generation) + "," + std::to_string(p.walks) + "," +
           (p.search_wall_s >= 0 ? common::FormatDouble(p.search_wall_s) : std::string()) + "," +
           common::FormatDouble(p.selection.mean_progress_rate) + "," +
           common::FormatDouble(p.selection.min_progress_rate) + "," + std::to_string(p.selection.falls) + "," +
           (std::isfinite(best_so_far) ? common::FormatDouble(best_so_far) : std::string()) + "\n";
  }
  common::WriteFileAtomically(dir + "/curve.csv", csv);

  common::Summary r;
  r.Add("scenario", name);
  r.Add("robot_type", s.problem.base_params.robot_type);
  r.Add("progress_rate_unit", unit);
  r.Add("validated_mean_progress_rate", v.mean_progress_rate);
  r.Add("validated_min_progress_rate", v.min_progress_rate);
  r.Add("validation_falls", v.falls);
  r.Add("validation_seeds", v.seeds);
  r.Add("validation_first_seed", static_cast<long long>(kFirstValidationSeed));
  r.Add("validated_mean_abs_deviation_y_m", v.mean_abs_deviation_y_m);
  r.Add("picked_generation", result.picked_generation);
  // Which won, the search or the start, and by how much on the same validation seeds.
  r.Add("returned", result.returned_start ? "start" : "search");
  r.Add("start_validated_mean_progress_rate", result.start_validation.mean_progress_rate);
  r.Add("start_validation_falls", result.start_validation.falls);
  r.Add("gain_over_start_progress_rate", v.mean_progress_rate - result.start_validation.mean_progress_rate);
  r.Add("selection_mean_progress_rate", returned.selection.mean_progress_rate);
  r.Add("selection_falls", returned.selection.falls);
  r.Add("selection_seeds", s.selection_seeds);
  r.Add("selection_first_seed", static_cast<long long>(kFirstSelectionSeed));
  r.Add("pick_candidates", static_cast<int>(picks.size()));
  r.Add("generations", generations);
  r.Add("walks", static_cast<long long>(result.search_walks + result.pick_walks + result.validation_walks));
  r.Add("search_walks", static_cast<long long>(result.search_walks));
  r.Add("pick_walks", static_cast<long long>(result.pick_walks));
  r.Add("validation_walks", static_cast<long long>(result.validation_walks));
  if (s.budget_walks > 0) r.Add("budget_walks", static_cast<long long>(s.budget_walks));
  if (s.budget_s > 0.0) r.Add("budget_s", s.budget_s);
  r.Add("controller", s.problem.controller);
  for (const auto& [key, value] : loop::PolicyKeys(loop::RecordPolicy(s.problem.policy.get()))) r.Add(key, value);
  r.Add("algorithm", optimize::AlgorithmName(config.algorithm));
  r.Add("seed", static_cast<long long>(config.seed));
  common::Summary genome;
  for (size_t i = 0; i < s.problem.gene_names.size(); ++i) genome.Add(s.problem.gene_names[i], result.genome[i]);
  r.Add("genome", genome);
  r.Add("threads", s.threads);
  r.Add("wall_time_s", result.wall_time_s);
  r.Add("search_wall_time_s", result.search_wall_time_s);
  r.Add("search_walks_per_second", search_rate);
  common::WriteFileAtomically(dir + "/report.json", r.ToJson() + "\n");
  return result;
}

}  // namespace naowalk::tuning
