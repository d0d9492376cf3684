// A learned policy as a plain file, evaluated without torch or Python: a multilayer perceptron
// on the normalised observation of a learning task, read from YAML. Two formats:
//
// naowalk-policy-2: the task's header, then the network.
//   format: naowalk-policy-2
//   task: run                      # the task it was trained on (tools/loop/run_task.h)
//   task_settings: {stride_period_s: 0.32, ...}   # the task's settings, by its one table
//   network:
//     observation_size: 67
//     action_size: 18
//     observation_mean: [...]      # observation_size numbers
//     observation_std: [...]       # observation_size numbers, each > 0
//     observation_clip: 0          # optional: the normalised observation clipped to +-this
//     layers:                      # in order; the last one's outputs are the action
//       - {inputs: 67, outputs: 64, activation: tanh, weights: [...], bias: [...]}
//       - {inputs: 64, outputs: 18, activation: none, weights: [...], bias: [...]}
//
// naowalk-policy-1 (the residual tasks walk-residual and push-residual, flat):
//   format: naowalk-policy-1
//   task: push-residual            # the task it was trained on, and its settings:
//   residual: step                 #   what the action moves (joints, step, step+joints)
//   episode_seconds: 10            #   the scale of the observation's episode-time feature
//   step_scale_x_m: 0.03           #   the task's residual scales and joints (optional: the
//   step_scale_y_m: 0.03           #   task's defaults, residual_joints empty = every joint)
//   step_scale_theta_rad: 0.1
//   residual_scale_rad: 0.05
//   residual_joints: []
//   gate_roll_rate_radps: 0        # optional gate: the residual acts only from a tick whose gyro
//   gate_pitch_rate_radps: 0       #   roll or pitch rate exceeds its threshold (0: none) for
//   gate_hold_s: 0                 #   gate_hold_s; otherwise the engine walks alone. No gate: always
//   observation_size: 85, action_size: 3, observation_mean, observation_std, observation_clip,
//   layers: as in network above
//
// weights are row-major (outputs x inputs): output j = activation(sum_i w[j inputs + i] x_i + b_j),
// as torch.nn.Linear's weight and bias. tools/python/naowalk/policy.py writes such files.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace naowalk::sim {
class YamlDocument;
}

namespace naowalk::loop {

enum class Activation { kNone, kTanh, kRelu };

struct MlpLayer {
  int inputs = 0, outputs = 0;
  Activation activation = Activation::kNone;
  std::vector<double> weights;  // outputs x inputs, row-major
  std::vector<double> bias;     // outputs
};

// The two layer buffers an evaluation works in: one per caller (a controller, a thread), so that
// a policy is read-only while it is evaluated.
struct MlpWorkspace {
  std::vector<double> a, b;
};

class MlpPolicy {
 public:
  // Throws sim::ConfigError naming the file, the key and what was expected (layer sizes that do
  // not chain, a std of 0, a weight count that is not inputs x outputs, ...).
  static MlpPolicy Load(const std::string& path);
  static MlpPolicy Parse(const std::string& yaml_text, const std::string& source_name);

  // Buffers sized for this policy.
  MlpWorkspace MakeWorkspace() const;
  // action = MLP(clip((observation - mean) / std)), in double precision, in a workspace from
  // MakeWorkspace(). No allocation.
  void Evaluate(const float* observation, float* action, MlpWorkspace& workspace) const;
  void Evaluate(const double* observation, double* action, MlpWorkspace& workspace) const;

  int observation_size() const { return static_cast<int>(mean_.size()); }
  int action_size() const { return layers_.empty() ? 0 : layers_.back().outputs; }
  int format_version() const { return format_version_; }
  const std::string& task() const { return task_; }
  // naowalk-policy-2: the task's settings by name, each within the task's table's range.
  const std::vector<std::pair<std::string, double>>& task_settings() const { return task_settings_; }
  const std::string& residual() const { return residual_; }
  double episode_seconds() const { return episode_seconds_; }
  const std::string& source() const { return source_; }
  double step_scale_x_m() const { return step_scale_x_m_; }
  double step_scale_y_m() const { return step_scale_y_m_; }
  double step_scale_theta_rad() const { return step_scale_theta_rad_; }
  double residual_scale_rad() const { return residual_scale_rad_; }
  const std::vector<std::string>& residual_joints() const { return residual_joints_; }
  // The gate (0, 0: none, the residual always acts).
  bool gated() const { return gate_roll_rate_radps_ > 0.0 || gate_pitch_rate_radps_ > 0.0; }
  double gate_roll_rate_radps() const { return gate_roll_rate_radps_; }
  double gate_pitch_rate_radps() const { return gate_pitch_rate_radps_; }
  double gate_hold_s() const { return gate_hold_s_; }

 private:
  friend MlpPolicy ReadMlpPolicy(const sim::YamlDocument& document);
  // The layers on the normalised observation in workspace.a; returns the buffer holding the action.
  const std::vector<double>& Forward(MlpWorkspace& workspace) const;
  double Normalise(double x, int i) const;

  int format_version_ = 1;
  std::string source_, task_, residual_;
  std::vector<std::pair<std::string, double>> task_settings_;
  double episode_seconds_ = 10.0;
  double clip_ = 0.0;  // 0: none
  double step_scale_x_m_ = 0.03, step_scale_y_m_ = 0.03, step_scale_theta_rad_ = 0.1;
  double residual_scale_rad_ = 0.05;
  std::vector<std::string> residual_joints_;
  double gate_roll_rate_radps_ = 0.0, gate_pitch_rate_radps_ = 0.0, gate_hold_s_ = 0.0;
  std::vector<double> mean_, std_;
  std::vector<MlpLayer> layers_;
  int widest_ = 0;  // the widest layer (or the observation), for the workspace
};

}  // namespace naowalk::loop
