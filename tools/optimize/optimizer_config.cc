#include "tools/optimize/optimizer_config.h"

#include <cctype>

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "tools/common/fnv1a.h"
#include "tools/common/summary.h"

namespace naowalk::optimize {
namespace {

[[noreturn]] void Fail(const std::string& where, const std::string& key, const std::string& expected,
                       const std::string& got) {
  throw std::runtime_error(where + ": " + key + ": expected " + expected + ", got " + got);
}

std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Sequence: return "a sequence";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Scalar: return common::QuoteInput(node.Scalar());
    default: return "nothing";
  }
}

std::string FormatDouble(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// Reads the keys of one YAML map, rejecting unknown keys and wrong types.
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string where, std::string path,
            std::set<std::string> known)
      : node_(node), where_(std::move(where)), path_(std::move(path)) {
    if (!node_.IsMap()) Fail(where_, path_.empty() ? "<root>" : path_, "a map", Describe(node_));
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second) Fail(where_, Key(key), "each key once", "a duplicate key");
      if (!known.count(key)) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        Fail(where_, Key(key), "one of the keys {" + list + "}", "unknown key " + common::QuoteInput(key));
      }
    }
  }

  std::string Key(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  bool Has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  YAML::Node Get(const std::string& key) const { return node_[key]; }

  void Int(const std::string& key, int lo, int hi, int* value) const {
    const YAML::Node n = node_[key];
    if (!n) return;
    const std::string what = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    long long v = 0;
    if (!n.IsScalar() || !ParseInt(n.Scalar(), &v)) Fail(where_, Key(key), what, Describe(n));
    if (v < lo || v > hi) Fail(where_, Key(key), what, std::to_string(v));
    *value = static_cast<int>(v);
  }

  void Bool(const std::string& key, bool* value) const {
    const YAML::Node n = node_[key];
    if (!n) return;
    const std::string v = n.IsScalar() ? n.Scalar() : "";
    if (v != "true" && v != "false") Fail(where_, Key(key), "true or false", Describe(n));
    *value = v == "true";
  }

  void U64(const std::string& key, uint64_t* value) const {
    const YAML::Node n = node_[key];
    if (!n) return;
    const std::string what = "an unsigned 64-bit integer";
    const std::string s = n.IsScalar() ? n.Scalar() : "";
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
      Fail(where_, Key(key), what, Describe(n));
    errno = 0;
    const unsigned long long v = std::strtoull(s.c_str(), nullptr, 10);
    if (errno == ERANGE) Fail(where_, Key(key), what, Describe(n));
    *value = v;
  }

  // lo_open: the lower end is excluded.
  void Double(const std::string& key, double lo, double hi, bool lo_open, double* value) const {
    const YAML::Node n = node_[key];
    if (!n) return;
    const std::string what = "a number in " + std::string(lo_open ? "(" : "[") + FormatDouble(lo) +
                             ", " + FormatDouble(hi) + "]";
    double v = 0.0;
    if (!n.IsScalar() || !ParseDouble(n.Scalar(), &v)) Fail(where_, Key(key), what, Describe(n));
    if (!(lo_open ? v > lo : v >= lo) || !(v <= hi)) Fail(where_, Key(key), what, FormatDouble(v));
    *value = v;
  }

  static bool ParseInt(const std::string& s, long long* v) {
    if (s.empty()) return false;
    char* end = nullptr;
    errno = 0;
    *v = std::strtoll(s.c_str(), &end, 10);
    return errno == 0 && *end == '\0';
  }

  static bool ParseDouble(const std::string& s, double* v) {
    if (s.empty()) return false;
    char* end = nullptr;
    *v = std::strtod(s.c_str(), &end);
    return *end == '\0' && std::isfinite(*v);
  }

 private:
  YAML::Node node_;
  std::string where_;
  std::string path_;
};

void CheckRange(bool ok, const std::string& where, const std::string& key, const std::string& what,
                const std::string& got) {
  if (!ok) Fail(where, key, what, got);
}

}  // namespace

std::string AlgorithmName(Algorithm algorithm) {
  return algorithm == Algorithm::kGa ? "ga" : "cma_es";
}

void ValidateOptimizerConfig(const OptimizerConfig& c, const std::vector<std::string>& allowed,
                             const std::string& where) {
  auto in = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
  CheckRange(c.population >= 2, where, "population", "an integer >= 2", std::to_string(c.population));
  CheckRange(c.generations >= 1, where, "generations", "an integer >= 1", std::to_string(c.generations));
  CheckRange(c.threads >= 0 && c.threads <= 1024, where, "threads", "an integer in [0, 1024]",
             std::to_string(c.threads));
  CheckRange(c.evaluations_per_candidate >= 1 && c.evaluations_per_candidate <= 1000, where,
             "evaluations_per_candidate", "an integer in [1, 1000]",
             std::to_string(c.evaluations_per_candidate));
  CheckRange(c.elite_count >= 0 && c.elite_count <= c.population - 1, where, "ga.elite_count",
             "an integer in [0, population - 1 = " + std::to_string(c.population - 1) + "]",
             std::to_string(c.elite_count));
  CheckRange(c.tournament_size >= 1 && c.tournament_size <= c.population, where,
             "ga.tournament_size",
             "an integer in [1, population = " + std::to_string(c.population) + "]",
             std::to_string(c.tournament_size));
  CheckRange(in(c.crossover_rate, 0, 1), where, "ga.crossover_rate", "a number in [0, 1]",
             FormatDouble(c.crossover_rate));
  CheckRange(in(c.blend_alpha, 0, 2), where, "ga.blend_alpha", "a number in [0, 2]",
             FormatDouble(c.blend_alpha));
  CheckRange(in(c.mutation_rate, 0, 1), where, "ga.mutation_rate", "a number in [0, 1]",
             FormatDouble(c.mutation_rate));
  CheckRange(c.mutation_sigma_fraction > 0 && c.mutation_sigma_fraction <= 1, where,
             "ga.mutation_sigma_fraction", "a number in (0, 1]",
             FormatDouble(c.mutation_sigma_fraction));
  CheckRange(c.initial_sigma_fraction > 0 && c.initial_sigma_fraction <= 1, where,
             "cma_es.initial_sigma_fraction", "a number in (0, 1]",
             FormatDouble(c.initial_sigma_fraction));
  const CmaNoiseHandling& h = c.cma_noise;
  CheckRange(h.reevaluation_rate > 0 && h.reevaluation_rate <= 1, where, "cma_es.noise_handling.reevaluation_rate",
             "a number in (0, 1]", FormatDouble(h.reevaluation_rate));
  CheckRange(h.theta > 0 && h.theta <= 2, where, "cma_es.noise_handling.theta", "a number in (0, 2]",
             FormatDouble(h.theta));
  CheckRange(h.cumulation > 0 && h.cumulation <= 1, where, "cma_es.noise_handling.cumulation",
             "a number in (0, 1]", FormatDouble(h.cumulation));
  CheckRange(h.sigma_factor == 0 || in(h.sigma_factor, 1, 2), where, "cma_es.noise_handling.sigma_factor",
             "0 (automatic) or a number in [1, 2]", FormatDouble(h.sigma_factor));
  CheckRange(in(h.evaluation_factor, 1, 4), where, "cma_es.noise_handling.evaluation_factor",
             "a number in [1, 4]", FormatDouble(h.evaluation_factor));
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
    CheckRange(std::isfinite(b.min) && std::isfinite(b.max), where, key,
               "finite min and max", FormatDouble(b.min) + ", " + FormatDouble(b.max));
    CheckRange(b.min <= b.max, where, key + ".max", "a number >= min = " + FormatDouble(b.min),
               FormatDouble(b.max));
  }
  if (!c.initial_guess.empty()) {
    CheckRange(c.initial_guess.size() == c.bounds.size(), where, "initial_guess",
               std::to_string(c.bounds.size()) + " values, one per bound",
               std::to_string(c.initial_guess.size()) + " values");
    for (size_t i = 0; i < c.bounds.size(); ++i) {
      const ParameterBound& b = c.bounds[i];
      CheckRange(in(c.initial_guess[i], b.min, b.max), where,
                 "bounds[" + std::to_string(i) + "].initial",
                 "a number in [" + FormatDouble(b.min) + ", " + FormatDouble(b.max) + "]",
                 FormatDouble(c.initial_guess[i]));
    }
  }
}

OptimizerConfig ParseOptimizerConfig(const std::string& yaml_text, const std::string& where,
                                     const std::vector<std::string>& allowed) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    Fail(where, "line " + std::to_string(e.mark.line + 1), "valid YAML", e.msg);
  }
  OptimizerConfig c;
  const MapReader top(root, where, "",
                      {"algorithm", "population", "generations", "seed", "threads",
                       "evaluations_per_candidate", "evaluation_budget", "ga", "cma_es", "bounds"});
  if (top.Has("algorithm")) {
    const YAML::Node n = top.Get("algorithm");
    const std::string s = n.IsScalar() ? n.Scalar() : "";
    if (s == "ga") c.algorithm = Algorithm::kGa;
    else if (s == "cma_es") c.algorithm = Algorithm::kCmaEs;
    else Fail(where, "algorithm", "\"ga\" or \"cma_es\"", Describe(n));
  }
  top.Int("population", 2, 1000000, &c.population);
  top.Int("generations", 1, 100000000, &c.generations);
  top.U64("seed", &c.seed);
  top.Int("threads", 0, 1024, &c.threads);
  top.Int("evaluations_per_candidate", 1, 1000, &c.evaluations_per_candidate);
  if (top.Has("evaluation_budget")) {
    int budget = 0;
    top.Int("evaluation_budget", 0, 2000000000, &budget);
    c.evaluation_budget = budget;
  }
  if (top.Has("ga")) {
    const MapReader ga(top.Get("ga"), where, "ga",
                       {"elite_count", "reevaluate_elites", "tournament_size", "crossover_rate",
                        "blend_alpha", "mutation_rate", "mutation_sigma_fraction"});
    ga.Int("elite_count", 0, c.population - 1, &c.elite_count);
    ga.Bool("reevaluate_elites", &c.reevaluate_elites);
    ga.Int("tournament_size", 1, c.population, &c.tournament_size);
    ga.Double("crossover_rate", 0, 1, false, &c.crossover_rate);
    ga.Double("blend_alpha", 0, 2, false, &c.blend_alpha);
    ga.Double("mutation_rate", 0, 1, false, &c.mutation_rate);
    ga.Double("mutation_sigma_fraction", 0, 1, true, &c.mutation_sigma_fraction);
  }
  if (top.Has("cma_es")) {
    const MapReader cma(top.Get("cma_es"), where, "cma_es", {"initial_sigma_fraction", "noise_handling"});
    cma.Double("initial_sigma_fraction", 0, 1, true, &c.initial_sigma_fraction);
    if (cma.Has("noise_handling")) {
      CmaNoiseHandling& h = c.cma_noise;
      const MapReader nh(cma.Get("noise_handling"), where, "cma_es.noise_handling",
                         {"reevaluation_rate", "theta", "cumulation", "sigma_factor", "evaluation_factor",
                          "max_evaluations_per_candidate"});
      h.enabled = true;
      nh.Double("reevaluation_rate", 0, 1, true, &h.reevaluation_rate);
      nh.Double("theta", 0, 2, true, &h.theta);
      nh.Double("cumulation", 0, 1, true, &h.cumulation);
      nh.Double("sigma_factor", 0, 2, false, &h.sigma_factor);
      nh.Double("evaluation_factor", 1, 4, false, &h.evaluation_factor);
      nh.Int("max_evaluations_per_candidate", 1, 1000, &h.max_evaluations_per_candidate);
    }
  }
  if (!top.Has("bounds")) Fail(where, "bounds", "a non-empty sequence of bounds", "nothing");
  const YAML::Node bounds = top.Get("bounds");
  if (!bounds.IsSequence() || bounds.size() == 0)
    Fail(where, "bounds", "a non-empty sequence of bounds", Describe(bounds));
  size_t with_initial = 0;
  for (size_t i = 0; i < bounds.size(); ++i) {
    const std::string key = "bounds[" + std::to_string(i) + "]";
    const MapReader b(bounds[i], where, key, {"name", "min", "max", "initial"});
    ParameterBound bound;
    const YAML::Node name = b.Get("name");
    if (!name || !name.IsScalar() || name.Scalar().empty())
      Fail(where, key + ".name", "a parameter name", name ? Describe(name) : "nothing");
    bound.name = name.Scalar();
    const double inf = HUGE_VAL;
    for (const char* k : {"min", "max"})
      if (!b.Has(k)) Fail(where, b.Key(k), "a number", "nothing");
    b.Double("min", -inf, inf, false, &bound.min);
    b.Double("max", -inf, inf, false, &bound.max);
    c.bounds.push_back(bound);
    if (b.Has("initial")) {
      double v = 0.0;
      b.Double("initial", -inf, inf, false, &v);
      c.initial_guess.push_back(v);
      ++with_initial;
    } else if (with_initial > 0) {
      Fail(where, b.Key("initial"), "an initial value (all bounds or none have one)", "nothing");
    }
  }
  if (with_initial > 0 && with_initial != c.bounds.size())
    Fail(where, "bounds[0].initial", "no initial value (all bounds or none have one)",
         FormatDouble(c.initial_guess[0]));
  ValidateOptimizerConfig(c, allowed, where);
  return c;
}

OptimizerConfig LoadOptimizerConfig(const std::string& yaml_path,
                                    const std::vector<std::string>& allowed) {
  std::ifstream in(yaml_path, std::ios::binary);
  if (!in) Fail(yaml_path, "<file>", "a readable YAML file", "a file that cannot be opened");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseOptimizerConfig(text.str(), yaml_path, allowed);
}

namespace {

std::string ToYamlImpl(const OptimizerConfig& c, bool for_fingerprint) {
  std::ostringstream o;
  o << "# naowalk optimizer: effective configuration\n";
  o << "algorithm: " << AlgorithmName(c.algorithm) << "\n";
  o << "population: " << c.population << "\n";
  if (!for_fingerprint) o << "generations: " << c.generations << "\n";
  o << "seed: " << c.seed << "\n";
  if (!for_fingerprint) o << "threads: " << c.threads << "\n";
  o << "evaluations_per_candidate: " << c.evaluations_per_candidate << "\n";
  if (!for_fingerprint && c.evaluation_budget > 0) o << "evaluation_budget: " << c.evaluation_budget << "\n";
  o << "ga:\n";
  o << "  elite_count: " << c.elite_count << "\n";
  // Written only when set, so that the runs and checkpoints from before the key keep their
  // fingerprint.
  if (c.reevaluate_elites) o << "  reevaluate_elites: true\n";
  o << "  tournament_size: " << c.tournament_size << "\n";
  o << "  crossover_rate: " << FormatDouble(c.crossover_rate) << "\n";
  o << "  blend_alpha: " << FormatDouble(c.blend_alpha) << "\n";
  o << "  mutation_rate: " << FormatDouble(c.mutation_rate) << "\n";
  o << "  mutation_sigma_fraction: " << FormatDouble(c.mutation_sigma_fraction) << "\n";
  o << "cma_es:\n";
  o << "  initial_sigma_fraction: " << FormatDouble(c.initial_sigma_fraction) << "\n";
  // Written only when enabled, so earlier runs keep their fingerprint.
  if (c.cma_noise.enabled) {
    const CmaNoiseHandling& h = c.cma_noise;
    o << "  noise_handling:\n";
    o << "    reevaluation_rate: " << FormatDouble(h.reevaluation_rate) << "\n";
    o << "    theta: " << FormatDouble(h.theta) << "\n";
    o << "    cumulation: " << FormatDouble(h.cumulation) << "\n";
    o << "    sigma_factor: " << FormatDouble(h.sigma_factor) << "\n";
    o << "    evaluation_factor: " << FormatDouble(h.evaluation_factor) << "\n";
    o << "    max_evaluations_per_candidate: " << h.max_evaluations_per_candidate << "\n";
  }
  o << "bounds:\n";
  for (size_t i = 0; i < c.bounds.size(); ++i) {
    const ParameterBound& b = c.bounds[i];
    // Names are emitted as double-quoted YAML strings.
    std::string quoted;
    for (char ch : b.name) {
      if (ch == '"' || ch == '\\') quoted += '\\';
      quoted += ch;
    }
    o << "  - {name: \"" << quoted << "\", min: " << FormatDouble(b.min)
      << ", max: " << FormatDouble(b.max);
    if (!c.initial_guess.empty()) o << ", initial: " << FormatDouble(c.initial_guess[i]);
    o << "}\n";
  }
  return o.str();
}

}  // namespace

std::string ToYaml(const OptimizerConfig& config) { return ToYamlImpl(config, false); }

uint64_t ConfigFingerprint(const OptimizerConfig& config) { return common::Fnv1a64(ToYamlImpl(config, true)); }

}  // namespace naowalk::optimize
