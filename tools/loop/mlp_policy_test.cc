// The policy file: a hand-computed network evaluates as written, and every malformed file is a
// ConfigError naming the file, the key and what was expected. (tests/python/test_policy.py holds
// the evaluation to torch's forward pass.)
#include "tools/loop/mlp_policy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/config_error.h"
#include "tools/loop/run_task.h"

namespace naowalk::loop {
namespace {

const std::string kTwoLayers = R"(format: naowalk-policy-1
task: push-residual
residual: step
episode_seconds: 6
observation_size: 2
action_size: 1
observation_mean: [1, -1]
observation_std: [2, 0.5]
layers:
  - {inputs: 2, outputs: 2, activation: tanh, weights: [1, 0, 0.5, -1], bias: [0, 0.25]}
  - {inputs: 2, outputs: 1, activation: none, weights: [2, -3], bias: [0.1]}
)";

TEST(MlpPolicy, EvaluatesAsWritten) {
  const MlpPolicy p = MlpPolicy::Parse(kTwoLayers, "two.yaml");
  EXPECT_EQ(p.observation_size(), 2);
  EXPECT_EQ(p.action_size(), 1);
  EXPECT_EQ(p.task(), "push-residual");
  EXPECT_EQ(p.residual(), "step");
  EXPECT_DOUBLE_EQ(p.episode_seconds(), 6.0);
  const double obs[2] = {3.0, -0.5};  // normalised: (1, 1)
  double action = 0;
  MlpWorkspace workspace = p.MakeWorkspace();
  p.Evaluate(obs, &action, workspace);
  const double h0 = std::tanh(1.0), h1 = std::tanh(0.5 - 1.0 + 0.25);
  EXPECT_DOUBLE_EQ(action, 2 * h0 - 3 * h1 + 0.1);
  const float obs_f[2] = {3.0f, -0.5f};
  float action_f = 0;
  p.Evaluate(obs_f, &action_f, workspace);
  EXPECT_FLOAT_EQ(action_f, static_cast<float>(action));
}

void ExpectError(const std::string& text, const std::string& part) {
  try {
    MlpPolicy::Parse(text, "bad.yaml");
    FAIL() << "expected a ConfigError with " << part;
  } catch (const sim::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
  }
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  return text.replace(at, from.size(), to);
}

TEST(MlpPolicy, MalformedFilesNameWhatIsWrong) {
  ExpectError(Replace(kTwoLayers, "naowalk-policy-1", "onnx"), "format");
  ExpectError(Replace(kTwoLayers, "observation_std: [2, 0.5]", "observation_std: [2, 0]"), "observation_std");
  ExpectError(Replace(kTwoLayers, "observation_mean: [1, -1]", "observation_mean: [1]"), "observation_mean");
  ExpectError(Replace(kTwoLayers, "{inputs: 2, outputs: 1,", "{inputs: 3, outputs: 1,"),
              "layers[1].inputs: expected 2");
  ExpectError(Replace(kTwoLayers, "weights: [2, -3]", "weights: [2]"), "layers[1].weights");
  ExpectError(Replace(kTwoLayers, "action_size: 1", "action_size: 2"), "action_size = 2");
  ExpectError(Replace(kTwoLayers, "activation: tanh", "activation: gelu"), "activation");
  ExpectError(Replace(kTwoLayers, "episode_seconds: 6", "episode_seconds: 6\nlearning_rate: 3"), "learning_rate");
  ExpectError(Replace(kTwoLayers, "task: push-residual\n", ""), "task");
}

// Format 2: the run task's header (its table's settings) and the network apart.
constexpr const char* kRunPolicy = R"(format: naowalk-policy-2
task: run
task_settings: {stride_period_s: 0.3, ramp_s: 0.4}
network:
  observation_size: 2
  action_size: 1
  observation_mean: [1, -1]
  observation_std: [2, 0.5]
  layers:
    - {inputs: 2, outputs: 1, activation: none, weights: [2, -3], bias: [0.1]}
)";

TEST(MlpPolicy, FormatTwoKeepsTheTaskHeaderApartFromTheNetwork) {
  const MlpPolicy p = MlpPolicy::Parse(kRunPolicy, "run.yaml");
  EXPECT_EQ(p.format_version(), 2);
  EXPECT_EQ(p.task(), "run");
  const RunSettings settings = RunSettingsOf(p);
  EXPECT_DOUBLE_EQ(settings.stride_period_s, 0.3);
  EXPECT_DOUBLE_EQ(settings.ramp_s, 0.4);
  EXPECT_DOUBLE_EQ(settings.action_scale_rad, RunSettings{}.action_scale_rad);  // the table's default
  EXPECT_EQ(p.task_settings().size(), RunSettingTable().size());
  const double obs[2] = {3.0, -0.5};  // normalised: (1, 1)
  double action = 0;
  MlpWorkspace workspace = p.MakeWorkspace();
  p.Evaluate(obs, &action, workspace);
  EXPECT_DOUBLE_EQ(action, 2 - 3 + 0.1);
}

TEST(MlpPolicy, FormatTwoErrorsNameTheKey) {
  ExpectError(Replace(kRunPolicy, "stride_period_s: 0.3", "stride_period_s: 9"), "task_settings.stride_period_s");
  ExpectError(Replace(kRunPolicy, "ramp_s: 0.4", "ramp: 0.4"), "ramp");
  ExpectError(Replace(kRunPolicy, "task: run", "task: fly"), "task");
  ExpectError(Replace(kRunPolicy, "action_size: 1", "action_size: 3"), "network.layers");
  ExpectError(Replace(kRunPolicy, "network:", "net:"), "network");
}

}  // namespace
}  // namespace naowalk::loop
