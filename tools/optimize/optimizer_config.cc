#include "tools/optimize/optimizer_config.h"

#include <cctype>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "sim/format_double.h"
#include "sim/strict_yaml.h"
#include "tools/common/fnv1a.h"
#include "tools/common/summary.h"

namespace naowalk::optimize {
namespace {

[[noreturn]] void Fail(const std::string& where, const std::string& key, const std::string& expected,
                       const std::string& got) {
  throw sim::ConfigError(where + ": " + key + ": expected " + expected + ", got " + got);
}

void CheckRange(bool ok, const std::string& where, const std::string& key, const std::string& what,
                const std::string& got) {
  if (!ok) Fail(where, key, what, got);
}

}  // namespace

std::string AlgorithmName(Algorithm algorithm) { return algorithm == Algorithm::kGa ? "ga" : "cma_es"; }

void ValidateOptimizerConfig(const OptimizerConfig& c, const std::vector<std::string>& allowed,
                             const std::string& where) {
  auto in = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
  CheckRange(c.population >= 2, where, "population", "an integer >= 2", std::to_string(c.population));
  CheckRange(c.generations >= 1, where, "generations", "an integer >= 1", std::to_string(c.generations));
  CheckRange(c.threads >= 0 && c.threads <= 1024, where, "threads", "an integer in [0, 1024]",
             std::to_string(c.threads));
  CheckRange(c.evaluations_per_candidate >= 1 && c.evaluations_per_candidate <= 1000, where,
             "evaluations_per_candidate", "an integer in [1, 1000]", std::to_string(c.evaluations_per_candidate));
  CheckRange(c.elite_count >= 0 && c.elite_count <= c.population - 1, where, "ga.elite_count",
             "an integer in [0, population - 1 = " + std::to_string(c.population - 1) + "]",
             std::to_string(c.elite_count));
  CheckRange(c.tournament_size >= 1 && c.tournament_size <= c.population, where, "ga.tournament_size",
             "an integer in [1, population = " + std::to_string(c.population) + "]", std::to_string(c.tournament_size));
  CheckRange(in(c.crossover_rate, 0, 1), where, "ga.crossover_rate", "a number in [0, 1]",
             FormatDouble(c.crossover_rate));
  CheckRange(in(c.blend_alpha, 0, 2), where, "ga.blend_alpha", "a number in [0, 2]", FormatDouble(c.blend_alpha));
  CheckRange(in(c.mutation_rate, 0, 1), where, "ga.mutation_rate", "a number in [0, 1]", FormatDouble(c.mutation_rate));
  CheckRange(c.mutation_sigma_fraction > 0 && c.mutation_sigma_fraction <= 1, where, "ga.mutation_sigma_fraction",
             "a number in (0, 1]", FormatDouble(c.mutation_sigma_fraction));
  CheckRange(c.initial_sigma_fraction > 0 && c.initial_sigma_fraction <= 1, where, "cma_es.initial_sigma_fraction",
             "a number in (0, 1]", FormatDouble(c.initial_sigma_fraction));
  const CmaNoiseHandling& h = c.cma_noise;
  CheckRange(h.reevaluation_rate > 0 && h.reevaluation_rate <= 1, where, "cma_es.noise_handling.reevaluation_rate",
             "a number in (0, 1]", FormatDouble(h.reevaluation_rate));
  CheckRange(h.theta > 0 && h.theta <= 2, where, "cma_es.noise_handling.theta", "a number in (0, 2]",
             FormatDouble(h.theta));
  CheckRange(h.cumulation > 0 && h.cumulation <= 1, where, "cma_es.noise_handling.cumulation", "a number in (0, 1]",
             FormatDouble(h.cumulation));
  CheckRange(h.sigma_factor == 0 || in(h.sigma_factor, 1, 2), where, "cma_es.noise_handling.sigma_factor",
             "0 (automatic) or a number in [1, 2]", FormatDouble(h.sigma_factor));
  CheckRange(in(h.evaluation_factor, 1, 4), where, "cma_es.noise_handling.evaluation_factor", "a number in [1, 4]",
             FormatDouble(h.evaluation_factor));
  CheckRange(h.max_evaluations_per_candidate >= c.evaluations_per_candidate && h.max_evaluations_per_candidate <= 1000,
             where, "cma_es.noise_handling.max_evaluations_per_candidate",
             "an integer in [evaluations_per_candidate = " + std::to_string(c.evaluations_per_candidate) + ", 1000]",
             std::to_string(h.max_evaluations_per_candidate));
  CheckRange(c.evaluation_budget >= 0, where, "evaluation_budget", "an integer >= 0",
             std::to_string(c.evaluation_budget));
  CheckRange(!c.bounds.empty(), where, "bounds", "a non-empty sequence of bounds", "none");
  const std::set<std::string> allowed_set(allowed.begin(), allowed.end());
  std::set<std::string> seen;
  for (size_t i = 0; i < c.bounds.size(); ++i) {
    const ParameterBound& b = c.bounds[i];
    const std::string key = "bounds[" + std::to_string(i) + "]";
    if (!allowed_set.empty() && !allowed_set.count(b.name)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      Fail(where, key + ".name", "one of {" + list + "}", common::QuoteInput(b.name));
    }
    CheckRange(!b.name.empty(), where, key + ".name", "a non-empty name", "\"\"");
    // Identifiers only: names are written back unquoted to config.yaml and history.csv.
    bool identifier = !std::isdigit(static_cast<unsigned char>(b.name[0]));
    for (char ch : b.name) identifier = identifier && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_');
    CheckRange(identifier, where, key + ".name", "a name of letters, digits and _", "a name with other characters");
    CheckRange(seen.insert(b.name).second, where, key + ".name", "a name not used before",
               "duplicate \"" + b.name + "\"");
    CheckRange(std::isfinite(b.min) && std::isfinite(b.max), where, key, "finite min and max",
               FormatDouble(b.min) + ", " + FormatDouble(b.max));
    CheckRange(b.min <= b.max, where, key + ".max", "a number >= min = " + FormatDouble(b.min), FormatDouble(b.max));
  }
  if (!c.initial_guess.empty()) {
    CheckRange(c.initial_guess.size() == c.bounds.size(), where, "initial_guess",
               std::to_string(c.bounds.size()) + " values, one per bound",
               std::to_string(c.initial_guess.size()) + " values");
    for (size_t i = 0; i < c.bounds.size(); ++i) {
      const ParameterBound& b = c.bounds[i];
      CheckRange(in(c.initial_guess[i], b.min, b.max), where, "bounds[" + std::to_string(i) + "].initial",
                 "a number in [" + FormatDouble(b.min) + ", " + FormatDouble(b.max) + "]",
                 FormatDouble(c.initial_guess[i]));
    }
  }
}

namespace {

// The one reader of an optimiser configuration, for a file and for text alike.
OptimizerConfig ReadOptimizerConfig(const sim::YamlDocument& document, const std::vector<std::string>& allowed) {
  using sim::YamlReader;
  const std::string& where = document.source();
  OptimizerConfig c;
  YamlReader top(document);
  std::string algorithm = AlgorithmName(c.algorithm);
  top.Read("algorithm", algorithm, {"ga", "cma_es"});
  c.algorithm = algorithm == "ga" ? Algorithm::kGa : Algorithm::kCmaEs;
  top.Read("population", c.population, 2, 1000000);
  top.Read("generations", c.generations, 1, 100000000);
  top.Read("seed", c.seed);
  top.Read("threads", c.threads, 0, 1024);
  top.Read("evaluations_per_candidate", c.evaluations_per_candidate, 1, 1000);
  top.Read("evaluation_budget", c.evaluation_budget, 0, int64_t{1} << 53);
  top.Section("ga", [&](YamlReader& ga) {
    ga.Read("elite_count", c.elite_count, 0, c.population - 1);
    ga.Read("reevaluate_elites", c.reevaluate_elites);
    ga.Read("tournament_size", c.tournament_size, 1, c.population);
    ga.Read("crossover_rate", c.crossover_rate, 0, 1);
    ga.Read("blend_alpha", c.blend_alpha, 0, 2);
    ga.Read("mutation_rate", c.mutation_rate, 0, 1);
    ga.ReadAbove("mutation_sigma_fraction", c.mutation_sigma_fraction, 0, 1);
  });
  top.Section("cma_es", [&](YamlReader& cma) {
    cma.ReadAbove("initial_sigma_fraction", c.initial_sigma_fraction, 0, 1);
    CmaNoiseHandling& h = c.cma_noise;
    h.enabled = cma.Has("noise_handling");
    cma.Section("noise_handling", [&](YamlReader& nh) {
      nh.ReadAbove("reevaluation_rate", h.reevaluation_rate, 0, 1);
      nh.ReadAbove("theta", h.theta, 0, 2);
      nh.ReadAbove("cumulation", h.cumulation, 0, 1);
      nh.Read("sigma_factor", h.sigma_factor, 0, 2);
      nh.Read("evaluation_factor", h.evaluation_factor, 1, 4);
      nh.Read("max_evaluations_per_candidate", h.max_evaluations_per_candidate, 1, 1000);
    });
  });
  size_t with_initial = 0;
  top.ReadSequence("bounds", "a non-empty sequence of bounds", [&](YamlReader& b, size_t i) {
    const std::string key = "bounds[" + std::to_string(i) + "]";
    ParameterBound bound;
    b.Read("name", bound.name);
    if (bound.name.empty()) Fail(where, key + ".name", "a parameter name", "nothing");
    const double inf = HUGE_VAL;
    for (const char* k : {"min", "max"})
      if (!b.Has(k)) Fail(where, key + "." + k, "a number", "nothing");
    b.Read("min", bound.min, -inf, inf);
    b.Read("max", bound.max, -inf, inf);
    c.bounds.push_back(bound);
    const bool has_initial = b.Has("initial");
    double v = 0.0;
    b.Read("initial", v, -inf, inf);  // also when missing: an unknown key's message lists it
    if (has_initial) {
      c.initial_guess.push_back(v);
      ++with_initial;
    } else if (with_initial > 0) {
      Fail(where, key + ".initial", "an initial value (all bounds or none have one)", "nothing");
    }
  });
  top.RejectUnknownKeys();
  if (c.bounds.empty()) Fail(where, "bounds", "a non-empty sequence of bounds", "nothing");
  if (with_initial > 0 && with_initial != c.bounds.size())
    Fail(where, "bounds[0].initial", "no initial value (all bounds or none have one)",
         FormatDouble(c.initial_guess[0]));
  ValidateOptimizerConfig(c, allowed, where);
  return c;
}

}  // namespace

OptimizerConfig ParseOptimizerConfig(const std::string& yaml_text, const std::string& where,
                                     const std::vector<std::string>& allowed) {
  return ReadOptimizerConfig(sim::ParseYamlText(yaml_text, where), allowed);
}

OptimizerConfig LoadOptimizerConfig(const std::string& yaml_path, const std::vector<std::string>& allowed) {
  return ReadOptimizerConfig(sim::LoadYamlFile(yaml_path), allowed);
}

namespace {

std::string ToYamlImpl(const OptimizerConfig& c, bool for_fingerprint) {
  sim::YamlWriter w;
  w.Key("algorithm", AlgorithmName(c.algorithm));
  w.Key("population", c.population);
  if (!for_fingerprint) w.Key("generations", c.generations);
  w.Key("seed", static_cast<unsigned long long>(c.seed));
  if (!for_fingerprint) w.Key("threads", c.threads);
  w.Key("evaluations_per_candidate", c.evaluations_per_candidate);
  if (!for_fingerprint && c.evaluation_budget > 0)
    w.Key("evaluation_budget", static_cast<long long>(c.evaluation_budget));
  w.BeginMap("ga")
      .Key("elite_count", c.elite_count)
      .Key("reevaluate_elites", c.reevaluate_elites)
      .Key("tournament_size", c.tournament_size)
      .Key("crossover_rate", c.crossover_rate)
      .Key("blend_alpha", c.blend_alpha)
      .Key("mutation_rate", c.mutation_rate)
      .Key("mutation_sigma_fraction", c.mutation_sigma_fraction)
      .EndMap();
  w.BeginMap("cma_es").Key("initial_sigma_fraction", c.initial_sigma_fraction);
  if (c.cma_noise.enabled) {
    const CmaNoiseHandling& h = c.cma_noise;
    w.BeginMap("noise_handling")
        .Key("reevaluation_rate", h.reevaluation_rate)
        .Key("theta", h.theta)
        .Key("cumulation", h.cumulation)
        .Key("sigma_factor", h.sigma_factor)
        .Key("evaluation_factor", h.evaluation_factor)
        .Key("max_evaluations_per_candidate", h.max_evaluations_per_candidate)
        .EndMap();
  }
  w.EndMap();
  w.BeginSequence("bounds");
  for (size_t i = 0; i < c.bounds.size(); ++i) {
    const ParameterBound& b = c.bounds[i];
    w.BeginFlowMap().Key("name", b.name).Key("min", b.min).Key("max", b.max);
    if (!c.initial_guess.empty()) w.Key("initial", c.initial_guess[i]);
    w.EndMap();
  }
  w.EndSequence();
  return "# naowalk optimizer: effective configuration\n" + w.Finish();
}

}  // namespace

std::string ToYaml(const OptimizerConfig& config) { return ToYamlImpl(config, false); }

uint64_t ConfigFingerprint(const OptimizerConfig& config) { return common::Fnv1a64(ToYamlImpl(config, true)); }

}  // namespace naowalk::optimize
