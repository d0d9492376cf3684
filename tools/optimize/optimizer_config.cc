#include "tools/optimize/optimizer_config.h"

#include <cctype>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <variant>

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

// What one numeric key accepts: a number (an integer with `integer`) in [min, max], or in
// (min, max] with `min_excluded`, or 0 as well with `zero_too`. An end that follows another key
// names it (`max_name` "population - 1"), so that a message shows where the number comes from.
struct Rule {
  bool integer = false;
  double min = 0.0, max = 0.0;
  bool min_excluded = false;
  bool zero_too = false;
  std::string min_name, max_name;

  bool Accepts(double v) const {
    if (zero_too && v == 0.0) return true;
    if (integer && v != std::floor(v)) return false;
    return (min_excluded ? v > min : v >= min) && v <= max;
  }
  // The same for a 64-bit member, compared exactly (an integer rule, whose ends are whole
  // doubles of at most 2^53, no excluded end and no zero_too).
  bool Accepts(int64_t v) const { return v >= static_cast<int64_t>(min) && v <= static_cast<int64_t>(max); }
  bool Accepts(int v) const { return Accepts(static_cast<double>(v)); }
  // "an integer in [0, population - 1 = 39]", "a number in (0, 1]", "0 (automatic) or a number in [1, 2]".
  std::string Expected() const {
    auto end = [&](double v, const std::string& name) {
      const std::string number = integer ? std::to_string(static_cast<long long>(v)) : FormatDouble(v);
      return name.empty() ? number : name + " = " + number;
    };
    return std::string(zero_too ? "0 (automatic) or " : "") + (integer ? "an integer in " : "a number in ") +
           (min_excluded ? "(" : "[") + end(min, min_name) + ", " + end(max, max_name) + "]";
  }
};

Rule Integer(double min, double max, const std::string& min_name = "", const std::string& max_name = "") {
  return {true, min, max, false, false, min_name, max_name};
}
Rule Number(double min, double max) { return {false, min, max, false, false, "", ""}; }
Rule Above(double min, double max) { return {false, min, max, true, false, "", ""}; }
Rule ZeroOr(Rule rule) {
  rule.zero_too = true;
  return rule;
}

// One range-checked key: where it is, the member it sets and its rule.
struct RangedKey {
  std::string section;  // "" (top level), "ga", "cma_es" or "cma_es.noise_handling"
  std::string key;
  std::variant<int*, int64_t*, double*> member;
  Rule rule;

  std::string Path() const { return section.empty() ? key : section + "." + key; }
};

// Every numeric key of `c` with the rule it must meet: the one place the ranges are written,
// for the reader (section by section, in this order) and for ValidateOptimizerConfig. A rule
// that follows another key (ga.elite_count follows population) takes its value from `c`, so
// the reader builds the table again for each section, after the keys before it are read.
std::vector<RangedKey> RangedKeys(OptimizerConfig& c) {
  CmaNoiseHandling& h = c.cma_noise;
  const std::string nh = "cma_es.noise_handling";
  return {
      {"", "population", &c.population, Integer(2, 1000000)},
      {"", "generations", &c.generations, Integer(1, 100000000)},
      {"", "threads", &c.threads, Integer(0, 1024)},
      {"", "evaluations_per_candidate", &c.evaluations_per_candidate, Integer(1, 1000)},
      {"", "evaluation_budget", &c.evaluation_budget, Integer(0, 9007199254740992.0)},  // 2^53
      {"ga", "elite_count", &c.elite_count, Integer(0, c.population - 1, "", "population - 1")},
      {"ga", "tournament_size", &c.tournament_size, Integer(1, c.population, "", "population")},
      {"ga", "crossover_rate", &c.crossover_rate, Number(0, 1)},
      {"ga", "blend_alpha", &c.blend_alpha, Number(0, 2)},
      {"ga", "mutation_rate", &c.mutation_rate, Number(0, 1)},
      {"ga", "mutation_sigma_fraction", &c.mutation_sigma_fraction, Above(0, 1)},
      {"cma_es", "initial_sigma_fraction", &c.initial_sigma_fraction, Above(0, 1)},
      {nh, "reevaluation_rate", &h.reevaluation_rate, Above(0, 1)},
      {nh, "theta", &h.theta, Above(0, 2)},
      {nh, "cumulation", &h.cumulation, Above(0, 1)},
      {nh, "sigma_factor", &h.sigma_factor, ZeroOr(Number(1, 2))},
      {nh, "evaluation_factor", &h.evaluation_factor, Number(1, 4)},
      {nh, "max_evaluations_per_candidate", &h.max_evaluations_per_candidate,
       Integer(c.evaluations_per_candidate, 1000, "evaluations_per_candidate")},
  };
}

// Reads the table's keys of one section (each with its rule's message on a bad value).
void ReadRangedKeys(sim::YamlReader& r, const std::string& section, OptimizerConfig& c) {
  for (const RangedKey& k : RangedKeys(c)) {
    if (k.section != section) continue;
    const auto accepts = [&k](auto v) { return k.rule.Accepts(v); };
    if (int64_t* const* p = std::get_if<int64_t*>(&k.member)) {
      r.Read(k.key, **p, k.rule.Expected(), std::function<bool(int64_t)>(accepts));
    } else if (int* const* q = std::get_if<int*>(&k.member)) {
      double v = **q;
      r.Read(k.key, v, k.rule.Expected(), std::function<bool(double)>(accepts));
      **q = static_cast<int>(v);
    } else {
      r.Read(k.key, *std::get<double*>(k.member), k.rule.Expected(), std::function<bool(double)>(accepts));
    }
  }
}

// A value as a file would give it, quoted as the reader quotes input, so that a value set in
// code is reported as the same value read from a file is.
std::string Quoted(int v) { return common::QuoteInput(std::to_string(v)); }
std::string Quoted(int64_t v) { return common::QuoteInput(std::to_string(v)); }
std::string Quoted(double v) { return common::QuoteInput(FormatDouble(v)); }

}  // namespace

std::string AlgorithmName(Algorithm algorithm) { return algorithm == Algorithm::kGa ? "ga" : "cma_es"; }

void ValidateOptimizerConfig(const OptimizerConfig& config, const std::vector<std::string>& allowed,
                             const std::string& where) {
  OptimizerConfig c = config;  // RangedKeys points into the configuration it describes
  for (const RangedKey& k : RangedKeys(c))
    std::visit(
        [&](auto* value) {
          if (!k.rule.Accepts(*value)) Fail(where, k.Path(), k.rule.Expected(), Quoted(*value));
        },
        k.member);
  CheckRange(!c.bounds.empty(), where, "bounds", "a non-empty sequence of bounds", "nothing");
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
    CheckRange(b.min <= b.max, where, key + ".max", "a number >= min = " + FormatDouble(b.min), Quoted(b.max));
  }
  if (!c.initial_guess.empty()) {
    CheckRange(c.initial_guess.size() == c.bounds.size(), where, "initial_guess",
               std::to_string(c.bounds.size()) + " values, one per bound",
               std::to_string(c.initial_guess.size()) + " values");
    for (size_t i = 0; i < c.bounds.size(); ++i) {
      const ParameterBound& b = c.bounds[i];
      CheckRange(c.initial_guess[i] >= b.min && c.initial_guess[i] <= b.max, where,
                 "bounds[" + std::to_string(i) + "].initial",
                 "a number in [" + FormatDouble(b.min) + ", " + FormatDouble(b.max) + "]", Quoted(c.initial_guess[i]));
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
  ReadRangedKeys(top, "", c);
  top.Read("seed", c.seed);
  top.Section("ga", [&](YamlReader& ga) {
    ReadRangedKeys(ga, "ga", c);
    ga.Read("reevaluate_elites", c.reevaluate_elites);
  });
  top.Section("cma_es", [&](YamlReader& cma) {
    ReadRangedKeys(cma, "cma_es", c);
    c.cma_noise.enabled = cma.Has("noise_handling");
    cma.Section("noise_handling", [&](YamlReader& nh) { ReadRangedKeys(nh, "cma_es.noise_handling", c); });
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
