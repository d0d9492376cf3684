"""Policies as plain files (naowalk-policy-1 YAML, tools/loop/mlp_policy.h), which naowalk's C++
evaluates without torch: write one from a torch MLP, read one back.

    from naowalk.policy import write_policy
    write_policy("push_residual.yaml", net, mean, std, task="push-residual", residual="step")

`net` is a torch.nn.Sequential of Linear layers, each optionally followed by Tanh or ReLU.
"""
import math

_ACTIVATIONS = {"Tanh": "tanh", "ReLU": "relu"}


def mlp_layers(net):
    """[(weight (outputs x inputs), bias, activation)] of a torch.nn.Sequential of Linear,
    Tanh and ReLU modules; anything else raises TypeError."""
    layers = []
    for module in net:
        name = type(module).__name__
        if name == "Linear":
            layers.append([module.weight.detach().double().cpu().numpy(),
                           module.bias.detach().double().cpu().numpy(), "none"])
        elif name in _ACTIVATIONS and layers and layers[-1][2] == "none":
            layers[-1][2] = _ACTIVATIONS[name]
        else:
            raise TypeError("naowalk.policy: expected Linear layers, each followed by at most one Tanh or ReLU, got "
                            + name)
    return [tuple(layer) for layer in layers]


def _numbers(values):
    out = []
    for v in values:
        v = float(v)
        if not math.isfinite(v):
            raise ValueError("naowalk.policy: expected finite numbers, got %r" % v)
        out.append(repr(v))
    return "[" + ", ".join(out) + "]"


def write_policy(path, net, mean, std, task="push-residual", residual="step", episode_seconds=10.0, header="",
                 residual_joints=None, step_scale_x_m=0.03, step_scale_y_m=0.03, step_scale_theta_rad=0.1,
                 residual_scale_rad=0.05, observation_clip=0.0, gate_roll_rate_radps=0.0, gate_pitch_rate_radps=0.0,
                 gate_hold_s=0.0):
    """Writes the policy file: the MLP's layers, the observation's normalisation and the task's
    residual settings (as naowalk.Env took them), so that C++ plays it as the Env did. With a gate
    (gate_roll_rate_radps or gate_pitch_rate_radps > 0) C++ plays the residual only for
    gate_hold_s from each tick whose |gyro roll| or |pitch rate| exceeds its threshold, and a zero
    residual otherwise: a trainer must act alike (tools/python/examples/train_push_residual.py)."""
    layers = mlp_layers(net)
    mean = [float(v) for v in mean]
    std = [float(v) for v in std]
    if len(mean) != layers[0][0].shape[1] or len(std) != len(mean):
        raise ValueError("naowalk.policy: expected mean and std of the network's %d inputs, got %d and %d"
                         % (layers[0][0].shape[1], len(mean), len(std)))
    lines = ["# " + line for line in header.splitlines()]
    lines += ["format: naowalk-policy-1", "task: " + task, "residual: " + residual,
              "episode_seconds: %r" % float(episode_seconds), "step_scale_x_m: %r" % float(step_scale_x_m),
              "step_scale_y_m: %r" % float(step_scale_y_m), "step_scale_theta_rad: %r" % float(step_scale_theta_rad),
              "residual_scale_rad: %r" % float(residual_scale_rad),
              "residual_joints: [" + ", ".join(residual_joints or []) + "]",
              "gate_roll_rate_radps: %r" % float(gate_roll_rate_radps),
              "gate_pitch_rate_radps: %r" % float(gate_pitch_rate_radps), "gate_hold_s: %r" % float(gate_hold_s),
              "observation_size: %d" % len(mean),
              "action_size: %d" % layers[-1][0].shape[0], "observation_mean: " + _numbers(mean),
              "observation_std: " + _numbers(std), "observation_clip: %r" % float(observation_clip), "layers:"]
    for weight, bias, activation in layers:
        lines.append("  - {inputs: %d, outputs: %d, activation: %s, weights: %s, bias: %s}"
                     % (weight.shape[1], weight.shape[0], activation, _numbers(weight.reshape(-1)), _numbers(bias)))
    with open(path, "w") as out:
        out.write("\n".join(lines) + "\n")


def write_task_policy(path, task, task_settings, layers, mean, std, observation_clip=0.0, header=""):
    """Writes a naowalk-policy-2 file: the task's header (its settings, by the task's table:
    naowalk.env.RUN_SETTINGS for "run"), then the network. `layers` is mlp_layers(net) of a torch
    network or a list of (weight (outputs x inputs), bias, activation) numpy arrays, activation
    "none", "tanh" or "relu"."""
    from .env import RUN_SETTINGS

    if task != "run":
        raise ValueError("naowalk.policy: task: expected run (format 2), got %r" % (task,))
    for key in task_settings:
        if key not in RUN_SETTINGS:
            raise ValueError("naowalk.policy: task_settings: expected keys of %s, got %r"
                             % (", ".join(RUN_SETTINGS), key))
    mean = [float(v) for v in mean]
    std = [float(v) for v in std]
    if len(mean) != layers[0][0].shape[1] or len(std) != len(mean):
        raise ValueError("naowalk.policy: expected mean and std of the network's %d inputs, got %d and %d"
                         % (layers[0][0].shape[1], len(mean), len(std)))
    settings = ", ".join("%s: %r" % (key, float(task_settings[key])) for key in RUN_SETTINGS if key in task_settings)
    lines = ["# " + line for line in header.splitlines()]
    lines += ["format: naowalk-policy-2", "task: " + task, "task_settings: {" + settings + "}", "network:",
              "  observation_size: %d" % len(mean), "  action_size: %d" % layers[-1][0].shape[0],
              "  observation_mean: " + _numbers(mean), "  observation_std: " + _numbers(std),
              "  observation_clip: %r" % float(observation_clip), "  layers:"]
    for weight, bias, activation in layers:
        if activation not in ("none", "tanh", "relu"):
            raise ValueError("naowalk.policy: activation: expected none, tanh or relu, got %r" % (activation,))
        lines.append("    - {inputs: %d, outputs: %d, activation: %s, weights: %s, bias: %s}"
                     % (weight.shape[1], weight.shape[0], activation, _numbers(weight.reshape(-1)), _numbers(bias)))
    tmp = path + ".tmp"
    with open(tmp, "w") as out:
        out.write("\n".join(lines) + "\n")
    import os
    os.replace(tmp, path)
