#include "tools/optimize/optimizer_config.h"

#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>

#include "sim/config_error.h"

namespace naowalk::optimize {
namespace {

const std::vector<std::string> kNames = {"step_x", "step_y", "step_theta", "z_swing"};

const char* kGood = R"(algorithm: ga
population: 30
generations: 50
seed: 18446744073709551615
threads: 2
evaluations_per_candidate: 3
ga:
  elite_count: 3
  tournament_size: 4
  crossover_rate: 0.8
  blend_alpha: 0.25
  mutation_rate: 0.1
  mutation_sigma_fraction: 0.05
cma_es:
  initial_sigma_fraction: 0.2
bounds:
  - {name: step_x, min: 0.0, max: 0.12, initial: 0.05}
  - {name: z_swing, min: 0.01, max: 0.05, initial: 0.02}
)";

// Message of the exception thrown by parsing `yaml`, or "" if none.
std::string ErrorOf(const std::string& yaml) {
  try {
    ParseOptimizerConfig(yaml, "ga.yaml", kNames);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(OptimizerConfig, ParsesEveryKey) {
  const OptimizerConfig c = ParseOptimizerConfig(kGood, "ga.yaml", kNames);
  EXPECT_EQ(c.algorithm, Algorithm::kGa);
  EXPECT_EQ(c.population, 30);
  EXPECT_EQ(c.generations, 50);
  EXPECT_EQ(c.seed, UINT64_MAX);
  EXPECT_EQ(c.threads, 2);
  EXPECT_EQ(c.evaluations_per_candidate, 3);
  EXPECT_EQ(c.elite_count, 3);
  EXPECT_EQ(c.tournament_size, 4);
  EXPECT_EQ(c.crossover_rate, 0.8);
  EXPECT_EQ(c.blend_alpha, 0.25);
  EXPECT_EQ(c.mutation_rate, 0.1);
  EXPECT_EQ(c.mutation_sigma_fraction, 0.05);
  EXPECT_EQ(c.initial_sigma_fraction, 0.2);
  ASSERT_EQ(c.bounds.size(), 2u);
  EXPECT_EQ(c.bounds[1].name, "z_swing");
  EXPECT_EQ(c.bounds[1].min, 0.01);
  EXPECT_EQ(c.bounds[1].max, 0.05);
  EXPECT_EQ(c.initial_guess, (std::vector<double>{0.05, 0.02}));
}

TEST(OptimizerConfig, MissingKeysTakeTheDocumentedDefaults) {
  const OptimizerConfig c = ParseOptimizerConfig("bounds: [{name: step_y, min: -0.05, max: 0.05}]", "ga.yaml", kNames);
  const OptimizerConfig defaults;
  EXPECT_EQ(c.algorithm, Algorithm::kGa);
  EXPECT_EQ(c.population, 40);
  EXPECT_EQ(c.generations, 300);
  EXPECT_EQ(c.seed, 1u);
  EXPECT_EQ(c.threads, 0);
  EXPECT_EQ(c.evaluations_per_candidate, 3);
  EXPECT_EQ(c.elite_count, defaults.elite_count);
  EXPECT_EQ(c.blend_alpha, defaults.blend_alpha);
  EXPECT_TRUE(c.initial_guess.empty());
}

TEST(OptimizerConfig, ToYamlRoundTripsExactly) {
  OptimizerConfig c = ParseOptimizerConfig(kGood, "ga.yaml", kNames);
  c.algorithm = Algorithm::kCmaEs;
  c.crossover_rate = 0.1 + 0.2;  // not representable in few digits: needs %.17g
  const std::string yaml = ToYaml(c);
  const OptimizerConfig back = ParseOptimizerConfig(yaml, "config.yaml", kNames);
  EXPECT_EQ(ToYaml(back), yaml);
  EXPECT_EQ(back.crossover_rate, c.crossover_rate);
  EXPECT_EQ(ConfigFingerprint(back), ConfigFingerprint(c));
}

TEST(OptimizerConfig, FingerprintIgnoresThreadsAndGenerationsOnly) {
  const OptimizerConfig c = ParseOptimizerConfig(kGood, "ga.yaml", kNames);
  OptimizerConfig other = c;
  other.threads = 7;
  other.generations = 999;
  EXPECT_EQ(ConfigFingerprint(other), ConfigFingerprint(c));
  other.seed = 2;
  EXPECT_NE(ConfigFingerprint(other), ConfigFingerprint(c));
  other = c;
  other.bounds[0].max = 0.13;
  EXPECT_NE(ConfigFingerprint(other), ConfigFingerprint(c));
}

TEST(OptimizerConfig, RejectsBadInputWithOneLineMessages) {
  const std::string b = "bounds: [{name: step_x, min: 0, max: 1}]\n";
  struct Case {
    std::string yaml;
    std::string message;
  };
  const std::vector<Case> cases = {
      {b + "populaton: 3\n",
       "ga.yaml: populaton: expected a known key, got unknown key \"populaton\"; did you mean population? (the "
       "other keys: algorithm, bounds, cma_es, evaluation_budget, evaluations_per_candidate, ga, generations, seed, "
       "threads)"},
      {b + "population: 1\n", "ga.yaml: population: expected an integer in [2, 1000000], got \"1\""},
      {b + "ga: {reevaluate_elites: sometimes}\n",
       "ga.yaml: ga.reevaluate_elites: expected true or false, got \"sometimes\""},
      {b + "population: many\n", "ga.yaml: population: expected an integer in [2, 1000000], got \"many\""},
      {b + "population: 2.5\n", "ga.yaml: population: expected an integer in [2, 1000000], got \"2.5\""},
      {b + "generations: 0\n", "ga.yaml: generations: expected an integer in [1, 100000000], got \"0\""},
      {b + "threads: -1\n", "ga.yaml: threads: expected an integer in [0, 1024], got \"-1\""},
      {b + "threads: 1025\n", "ga.yaml: threads: expected an integer in [0, 1024], got \"1025\""},
      {b + "seed: -3\n", "ga.yaml: seed: expected an unsigned 64-bit integer, got \"-3\""},
      {b + "algorithm: pso\n", "ga.yaml: algorithm: expected one of ga|cma_es, got \"pso\""},
      {b + "ga: {crossover_rate: 1.5}\n", "ga.yaml: ga.crossover_rate: expected a number in [0, 1], got \"1.5\""},
      {b + "ga: {mutation_rate: -0.1}\n", "ga.yaml: ga.mutation_rate: expected a number in [0, 1], got \"-0.1\""},
      {b + "ga: {elite: 2}\n",
       "ga.yaml: ga.elite: expected one of the keys {blend_alpha, crossover_rate, elite_count, "
       "mutation_rate, mutation_sigma_fraction, reevaluate_elites, tournament_size}, got unknown key \"elite\""},
      {b + "ga: [1, 2]\n", "ga.yaml: ga: expected a mapping of keys, got a sequence"},
      {"population: 4\n", "ga.yaml: bounds: expected a non-empty sequence of bounds, got nothing"},
      {"bounds: [{name: step_x, min: 0.2, max: 0.1}]\n",
       "ga.yaml: bounds[0].max: expected a number >= min = 0.2, got \"0.1\""},
      {"bounds: [{name: step_x, min: 0, max: 1}, {name: knee, min: 0, max: 1}]\n",
       "ga.yaml: bounds[1].name: expected one of {step_x, step_y, step_theta, z_swing}, got "
       "\"knee\""},
      {"bounds: [{name: step_x, min: 0, max: 1}, {name: step_x, min: 0, max: 2}]\n",
       "ga.yaml: bounds[1].name: expected a name not used before, got duplicate \"step_x\""},
      {"bounds: [{name: step_x, min: 0, max: wide}]\n",
       "ga.yaml: bounds[0].max: expected a number in [-inf, inf], got \"wide\""},
      {"bounds: [{name: step_x, min: 0}]\n", "ga.yaml: bounds[0].max: expected a number, got nothing"},
      {"bounds: [{name: step_x, min: 0, max: 1, inital: 0.5}]\n",
       "ga.yaml: bounds[0].inital: expected a known key, got unknown key \"inital\"; did you mean initial? (the other "
       "keys: max, min, name)"},
      {"bounds: [{name: step_x, min: 0, max: 1, initial: 2}]\n",
       "ga.yaml: bounds[0].initial: expected a number in [0, 1], got \"2\""},
      {"bounds: [{name: step_x, min: 0, max: 1, initial: 0.5}, {name: step_y, min: 0, max: 1}]\n",
       "ga.yaml: bounds[1].initial: expected an initial value (all bounds or none have one), got "
       "nothing"},
      {b + "population: 4\npopulation: 5\n", "ga.yaml: population: expected each key once, got a duplicate key"},
      {b + "ga: {elite_count: 40}\n",
       "ga.yaml: ga.elite_count: expected an integer in [0, population - 1 = 39], got \"40\""},
      {b + "evaluation_budget: -5\n",
       "ga.yaml: evaluation_budget: expected an integer in [0, 9007199254740992], got \"-5\""},
      {b + "cma_es: {noise_handling: {theta: 0}}\n",
       "ga.yaml: cma_es.noise_handling.theta: expected a number in (0, 2], got \"0\""},
      {b + "cma_es: {noise_handling: {rate: 0.3}}\n",
       "ga.yaml: cma_es.noise_handling.rate: expected one of the keys {cumulation, evaluation_factor, "
       "max_evaluations_per_candidate, reevaluation_rate, sigma_factor, theta}, got unknown key \"rate\""},
      {b + "cma_es: {noise_handling: {sigma_factor: 0.5}}\n",
       "ga.yaml: cma_es.noise_handling.sigma_factor: expected 0 (automatic) or a number in [1, 2], got \"0.5\""},
      {b + "evaluations_per_candidate: 4\ncma_es: {noise_handling: {max_evaluations_per_candidate: 3}}\n",
       "ga.yaml: cma_es.noise_handling.max_evaluations_per_candidate: expected an integer in "
       "[evaluations_per_candidate = 4, 1000], got \"3\""},
      {b + "cma_es: {noise_handling: on}\n", "ga.yaml: cma_es.noise_handling: expected a mapping of keys, got \"on\""},
  };
  for (const Case& c : cases) EXPECT_EQ(ErrorOf(c.yaml), c.message) << c.yaml;
}

// Each range is written once, so a value out of range reads the same from a file as from a
// command-line override or a config built in code (ValidateOptimizerConfig): every ranged key,
// and the ranges that follow another key (elite_count and tournament_size follow population,
// which naowalk optimize --population overrides).
TEST(OptimizerConfig, AValueOutOfRangeIsReportedTheSameFromTheFileAndFromAnOverride) {
  const std::string b = "bounds: [{name: step_x, min: 0, max: 1}]\n";
  struct Case {
    std::string yaml;                           // the value in a file, after `b`
    std::function<void(OptimizerConfig&)> set;  // the same value set in code
    std::string message;                        // either way, "ga.yaml" standing for the file
  };
  const std::vector<Case> cases = {
      {"population: 1\n", [](OptimizerConfig& c) { c.population = 1; },
       "population: expected an integer in [2, 1000000], got \"1\""},
      {"generations: 0\n", [](OptimizerConfig& c) { c.generations = 0; },
       "generations: expected an integer in [1, 100000000], got \"0\""},
      {"threads: 1025\n", [](OptimizerConfig& c) { c.threads = 1025; },
       "threads: expected an integer in [0, 1024], got \"1025\""},
      {"evaluations_per_candidate: 1001\n", [](OptimizerConfig& c) { c.evaluations_per_candidate = 1001; },
       "evaluations_per_candidate: expected an integer in [1, 1000], got \"1001\""},
      {"evaluation_budget: -5\n", [](OptimizerConfig& c) { c.evaluation_budget = -5; },
       "evaluation_budget: expected an integer in [0, 9007199254740992], got \"-5\""},
      {"population: 2\nga: {elite_count: 2}\n",
       [](OptimizerConfig& c) {
         c.elite_count = 2;
         c.population = 2;  // --population 2
       },
       "ga.elite_count: expected an integer in [0, population - 1 = 1], got \"2\""},
      {"population: 3\nga: {tournament_size: 4}\n",
       [](OptimizerConfig& c) {
         c.tournament_size = 4;
         c.population = 3;
       },
       "ga.tournament_size: expected an integer in [1, population = 3], got \"4\""},
      {"ga: {crossover_rate: 1.5}\n", [](OptimizerConfig& c) { c.crossover_rate = 1.5; },
       "ga.crossover_rate: expected a number in [0, 1], got \"1.5\""},
      {"ga: {blend_alpha: 2.5}\n", [](OptimizerConfig& c) { c.blend_alpha = 2.5; },
       "ga.blend_alpha: expected a number in [0, 2], got \"2.5\""},
      {"ga: {mutation_rate: -0.1}\n", [](OptimizerConfig& c) { c.mutation_rate = -0.1; },
       "ga.mutation_rate: expected a number in [0, 1], got \"-0.1\""},
      {"ga: {mutation_sigma_fraction: 0}\n", [](OptimizerConfig& c) { c.mutation_sigma_fraction = 0; },
       "ga.mutation_sigma_fraction: expected a number in (0, 1], got \"0\""},
      {"cma_es: {initial_sigma_fraction: 1.5}\n", [](OptimizerConfig& c) { c.initial_sigma_fraction = 1.5; },
       "cma_es.initial_sigma_fraction: expected a number in (0, 1], got \"1.5\""},
      {"cma_es: {noise_handling: {reevaluation_rate: 0}}\n",
       [](OptimizerConfig& c) { c.cma_noise.reevaluation_rate = 0; },
       "cma_es.noise_handling.reevaluation_rate: expected a number in (0, 1], got \"0\""},
      {"cma_es: {noise_handling: {theta: 3}}\n", [](OptimizerConfig& c) { c.cma_noise.theta = 3; },
       "cma_es.noise_handling.theta: expected a number in (0, 2], got \"3\""},
      {"cma_es: {noise_handling: {cumulation: 1.5}}\n", [](OptimizerConfig& c) { c.cma_noise.cumulation = 1.5; },
       "cma_es.noise_handling.cumulation: expected a number in (0, 1], got \"1.5\""},
      {"cma_es: {noise_handling: {sigma_factor: 0.5}}\n", [](OptimizerConfig& c) { c.cma_noise.sigma_factor = 0.5; },
       "cma_es.noise_handling.sigma_factor: expected 0 (automatic) or a number in [1, 2], got \"0.5\""},
      {"cma_es: {noise_handling: {evaluation_factor: 5}}\n",
       [](OptimizerConfig& c) { c.cma_noise.evaluation_factor = 5; },
       "cma_es.noise_handling.evaluation_factor: expected a number in [1, 4], got \"5\""},
      {"evaluations_per_candidate: 4\ncma_es: {noise_handling: {max_evaluations_per_candidate: 3}}\n",
       [](OptimizerConfig& c) {
         c.evaluations_per_candidate = 4;
         c.cma_noise.max_evaluations_per_candidate = 3;
       },
       "cma_es.noise_handling.max_evaluations_per_candidate: expected an integer in [evaluations_per_candidate = 4, "
       "1000], got \"3\""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.yaml);
    EXPECT_EQ(ErrorOf(b + c.yaml), "ga.yaml: " + c.message);
    OptimizerConfig config = ParseOptimizerConfig(b, "ga.yaml", kNames);
    c.set(config);
    try {
      ValidateOptimizerConfig(config, kNames, "ga.yaml");
      ADD_FAILURE() << "no ConfigError";
    } catch (const sim::ConfigError& e) {
      EXPECT_EQ(std::string(e.what()), "ga.yaml: " + c.message);
    }
  }
  // The ends themselves are inside: the same table reads and validates them.
  const OptimizerConfig ends = ParseOptimizerConfig(
      b + "population: 2\ngenerations: 1\nevaluation_budget: 9007199254740992\n"
          "ga: {elite_count: 1, tournament_size: 2, mutation_sigma_fraction: 1}\n"
          "cma_es: {noise_handling: {sigma_factor: 0, theta: 2, max_evaluations_per_candidate: 3}}\n",
      "ga.yaml", kNames);
  EXPECT_NO_THROW(ValidateOptimizerConfig(ends, kNames, "ga.yaml"));
  EXPECT_EQ(ends.evaluation_budget, int64_t{1} << 53);
  EXPECT_EQ(ErrorOf(b + "evaluation_budget: 9007199254740993\n"),
            "ga.yaml: evaluation_budget: expected an integer in [0, 9007199254740992], got \"9007199254740993\"");
}

TEST(OptimizerConfig, BadYamlAndMissingFileNameTheFile) {
  EXPECT_EQ(ErrorOf("population: [1,\n"),
            "ga.yaml:2: expected valid YAML, got a syntax error: end of sequence flow not found");
  try {
    LoadOptimizerConfig("/nonexistent/ga.yaml", kNames);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/ga.yaml: expected a readable YAML file, got no such file");
  }
}

// The shipped example uses the paper's 8 walk parameters.
TEST(OptimizerConfig, ShippedExampleLoads) {
  const std::vector<std::string> paper = {"step_x", "step_y", "step_theta", "z_swing", "t_ss", "torso_inclination",
                                          "a_z",    "a_torso"};
  const OptimizerConfig c =
      LoadOptimizerConfig(std::string(NAOWALK_SOURCE_DIR) + "/tools/optimize/ga_example.yaml", paper);
  ASSERT_EQ(c.bounds.size(), 8u);
  for (size_t i = 0; i < 8; ++i) EXPECT_EQ(c.bounds[i].name, paper[i]);
  EXPECT_EQ(c.evaluations_per_candidate, 3);
  EXPECT_EQ(c.initial_guess.size(), 8u);
}

TEST(OptimizerConfig, ReevaluateElitesIsReadAndRoundTrips) {
  const std::string b = "bounds: [{name: step_x, min: 0, max: 1}]\n";
  EXPECT_FALSE(ParseOptimizerConfig(b, "ga.yaml", kNames).reevaluate_elites);
  const OptimizerConfig c = ParseOptimizerConfig(b + "ga: {reevaluate_elites: true}\n", "ga.yaml", kNames);
  EXPECT_TRUE(c.reevaluate_elites);
  EXPECT_TRUE(ParseOptimizerConfig(ToYaml(c), "config.yaml", kNames).reevaluate_elites);
}

TEST(OptimizerConfig, EmptyAllowedListAcceptsAnyName) {
  EXPECT_NO_THROW(ParseOptimizerConfig("bounds: [{name: anything, min: 0, max: 1}]", "ga.yaml", {}));
}

}  // namespace
}  // namespace naowalk::optimize

namespace naowalk::optimize {
namespace {

TEST(OptimizerConfig, NoiseHandlingAndBudgetAreReadAndRoundTrip) {
  const std::string b = "bounds: [{name: step_x, min: 0, max: 1}]\n";
  const OptimizerConfig plain = ParseOptimizerConfig(b + "algorithm: cma_es\n", "ga.yaml", kNames);
  EXPECT_FALSE(plain.cma_noise.enabled);
  EXPECT_EQ(plain.evaluation_budget, 0);
  const OptimizerConfig c = ParseOptimizerConfig(
      b + "algorithm: cma_es\nevaluation_budget: 11520\n"
          "cma_es: {noise_handling: {reevaluation_rate: 0.25, max_evaluations_per_candidate: 20}}\n",
      "ga.yaml", kNames);
  EXPECT_TRUE(c.cma_noise.enabled);
  EXPECT_EQ(c.cma_noise.reevaluation_rate, 0.25);
  EXPECT_EQ(c.cma_noise.max_evaluations_per_candidate, 20);
  EXPECT_EQ(c.cma_noise.theta, CmaNoiseHandling{}.theta);  // unset keys take the defaults
  EXPECT_EQ(c.evaluation_budget, 11520);
  const OptimizerConfig back = ParseOptimizerConfig(ToYaml(c), "config.yaml", kNames);
  EXPECT_EQ(ToYaml(back), ToYaml(c));
  EXPECT_TRUE(back.cma_noise.enabled);
  // Noise handling changes the search, so the fingerprint; the budget, like generations, does not.
  EXPECT_NE(ConfigFingerprint(c), ConfigFingerprint(plain));
  OptimizerConfig other = c;
  other.evaluation_budget = 1;
  EXPECT_EQ(ConfigFingerprint(other), ConfigFingerprint(c));
}

}  // namespace
}  // namespace naowalk::optimize
