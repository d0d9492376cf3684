#include "tools/loop/mlp_policy.h"

#include <algorithm>
#include <cmath>

#include "sim/config_error.h"
#include "sim/strict_yaml.h"
#include "tools/loop/run_task.h"

namespace naowalk::loop {
namespace {

constexpr int kMaxWidth = 4096;

// The network part: normalisation and layers (the top level of format 1, `network` of format 2).
void ReadNetwork(sim::YamlReader& r, std::vector<double>& mean, std::vector<double>& std_dev, double& clip,
                 std::vector<MlpLayer>& layers) {
  int observation_size = 0, action_size = 0;
  r.Read("observation_size", observation_size, 1, kMaxWidth);
  r.Read("action_size", action_size, 1, kMaxWidth);
  for (const char* key : {"observation_size", "action_size"})
    if (!r.Has(key)) throw sim::ConfigError(r.Where(key) + ": expected a value, got nothing");
  r.Read("observation_mean", mean, static_cast<size_t>(observation_size), -1e9, 1e9);
  r.Read("observation_std", std_dev, static_cast<size_t>(observation_size), 1e-12, 1e9);
  r.Read("observation_clip", clip, 0.0, 1e9);
  for (const char* key : {"observation_mean", "observation_std"})
    if (!r.Has(key))
      throw sim::ConfigError(r.Where(key) + ": expected " + std::to_string(observation_size) + " numbers, got nothing");
  int width = observation_size;
  r.ReadSequence("layers", "a sequence of layers", [&](sim::YamlReader& l, size_t index) {
    MlpLayer layer;
    l.Read("inputs", layer.inputs, 1, kMaxWidth);
    l.Read("outputs", layer.outputs, 1, kMaxWidth);
    if (layer.inputs != width)
      throw sim::ConfigError(l.Where("inputs") + ": expected " + std::to_string(width) + " (the " +
                             (index == 0 ? std::string("observation size") : "previous layer's outputs") + "), got " +
                             std::to_string(layer.inputs));
    std::string activation = "none";
    l.Read("activation", activation, {"none", "tanh", "relu"});
    layer.activation = activation == "tanh"   ? Activation::kTanh
                       : activation == "relu" ? Activation::kRelu
                                              : Activation::kNone;
    l.Read("weights", layer.weights, static_cast<size_t>(layer.inputs) * layer.outputs, -1e9, 1e9);
    l.Read("bias", layer.bias, static_cast<size_t>(layer.outputs), -1e9, 1e9);
    for (const char* key : {"weights", "bias"})
      if (!l.Has(key)) throw sim::ConfigError(l.Where(key) + ": expected the layer's numbers, got nothing");
    width = layer.outputs;
    layers.push_back(std::move(layer));
  });
  if (layers.empty()) throw sim::ConfigError(r.Where("layers") + ": expected at least one layer, got none");
  if (width != action_size)
    throw sim::ConfigError(r.Where("layers") + ": expected the last layer to give action_size = " +
                           std::to_string(action_size) + " outputs, got " + std::to_string(width));
}

// The task header of format 2: each setting of the task's table, within its range.
void ReadTaskSettings(sim::YamlReader& r, const std::string& task,
                      std::vector<std::pair<std::string, double>>& settings) {
  if (task != "run") return;
  RunSettings defaults;
  for (const TaskSetting& s : RunSettingTable()) {
    double value = defaults.*s.member;
    r.Read(s.name, value, s.min, s.max, s.unit);
    settings.emplace_back(s.name, value);
  }
}

}  // namespace

// The one reader of a policy file, for a file and for text alike.
MlpPolicy ReadMlpPolicy(const sim::YamlDocument& document) {
  sim::YamlReader r(document);
  MlpPolicy p;
  p.source_ = document.source();
  std::string format;
  r.Read("format", format, {"naowalk-policy-1", "naowalk-policy-2"});
  if (format.empty())
    throw sim::ConfigError(r.Where("format") + ": expected naowalk-policy-1 or naowalk-policy-2, got nothing");
  if (format == "naowalk-policy-2") {
    p.format_version_ = 2;
    r.Read("task", p.task_, {"run"});
    if (!r.Has("task")) throw sim::ConfigError(r.Where("task") + ": expected a value, got nothing");
    r.Section("task_settings", [&](sim::YamlReader& t) { ReadTaskSettings(t, p.task_, p.task_settings_); });
    if (!r.Has("network")) throw sim::ConfigError(r.Where("network") + ": expected the network, got nothing");
    r.Section("network", [&](sim::YamlReader& n) { ReadNetwork(n, p.mean_, p.std_, p.clip_, p.layers_); });
  } else {
    r.Read("task", p.task_, {"walk-residual", "push-residual"});
    r.Read("residual", p.residual_, {"joints", "step", "step+joints"});
    r.Read("episode_seconds", p.episode_seconds_, 0.02, 3600.0, "s");
    r.Read("step_scale_x_m", p.step_scale_x_m_, 0.0, 0.1, "m");
    r.Read("step_scale_y_m", p.step_scale_y_m_, 0.0, 0.1, "m");
    r.Read("step_scale_theta_rad", p.step_scale_theta_rad_, 0.0, 0.5, "rad");
    r.Read("residual_scale_rad", p.residual_scale_rad_, 0.0, 1.0, "rad");
    r.Read("residual_joints", p.residual_joints_);
    r.Read("gate_roll_rate_radps", p.gate_roll_rate_radps_, 0.0, 100.0, "rad/s");
    r.Read("gate_pitch_rate_radps", p.gate_pitch_rate_radps_, 0.0, 100.0, "rad/s");
    r.Read("gate_hold_s", p.gate_hold_s_, 0.0, 3600.0, "s");
    if (p.gated() && p.gate_hold_s_ < 0.02)
      throw sim::ConfigError(r.Where("gate_hold_s") + ": expected at least one tick (0.02 s) with a gate, got " +
                             std::to_string(p.gate_hold_s_));
    for (const char* key : {"task", "residual"})
      if (!r.Has(key)) throw sim::ConfigError(r.Where(key) + ": expected a value, got nothing");
    ReadNetwork(r, p.mean_, p.std_, p.clip_, p.layers_);
  }
  r.RejectUnknownKeys();
  int widest = p.observation_size();
  for (const MlpLayer& layer : p.layers_) widest = std::max(widest, layer.outputs);
  p.widest_ = widest;
  return p;
}

MlpPolicy MlpPolicy::Load(const std::string& path) { return ReadMlpPolicy(sim::LoadYamlFile(path)); }

MlpPolicy MlpPolicy::Parse(const std::string& yaml_text, const std::string& source_name) {
  return ReadMlpPolicy(sim::ParseYamlText(yaml_text, source_name));
}

double MlpPolicy::Normalise(double x, int i) const {
  const double z = (x - mean_[i]) / std_[i];
  return clip_ > 0.0 ? std::clamp(z, -clip_, clip_) : z;
}

MlpWorkspace MlpPolicy::MakeWorkspace() const {
  MlpWorkspace workspace;
  workspace.a.assign(static_cast<size_t>(widest_), 0.0);
  workspace.b.assign(static_cast<size_t>(widest_), 0.0);
  return workspace;
}

const std::vector<double>& MlpPolicy::Forward(MlpWorkspace& workspace) const {
  std::vector<double>* in = &workspace.a;
  std::vector<double>* out = &workspace.b;
  for (const MlpLayer& layer : layers_) {
    const double* x = in->data();
    for (int j = 0; j < layer.outputs; ++j) {
      const double* w = layer.weights.data() + static_cast<size_t>(j) * layer.inputs;
      double sum = layer.bias[j];
      for (int i = 0; i < layer.inputs; ++i) sum += w[i] * x[i];
      if (layer.activation == Activation::kTanh) sum = std::tanh(sum);
      if (layer.activation == Activation::kRelu) sum = std::max(0.0, sum);
      (*out)[j] = sum;
    }
    std::swap(in, out);
  }
  return *in;
}

void MlpPolicy::Evaluate(const double* observation, double* action, MlpWorkspace& workspace) const {
  for (int i = 0; i < observation_size(); ++i) workspace.a[i] = Normalise(observation[i], i);
  const std::vector<double>& y = Forward(workspace);
  std::copy(y.begin(), y.begin() + action_size(), action);
}

void MlpPolicy::Evaluate(const float* observation, float* action, MlpWorkspace& workspace) const {
  for (int i = 0; i < observation_size(); ++i) workspace.a[i] = Normalise(static_cast<double>(observation[i]), i);
  const std::vector<double>& y = Forward(workspace);
  for (int k = 0; k < action_size(); ++k) action[k] = static_cast<float>(y[k]);
}

}  // namespace naowalk::loop
