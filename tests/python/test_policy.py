"""The policy file (naowalk.policy.write_policy) evaluated by naowalk's C++ equals torch's
forward pass: to 1e-9 against torch in double precision, to 1e-6 against torch's float32."""
import numpy as np
import pytest

import naowalk
from naowalk.policy import write_policy

torch = pytest.importorskip("torch")


@pytest.mark.parametrize("activation", ["Tanh", "ReLU"])
def test_cpp_evaluation_equals_torch(tmp_path, activation):
    torch.manual_seed(7)
    act = getattr(torch.nn, activation)
    net = torch.nn.Sequential(torch.nn.Linear(85, 64), act(), torch.nn.Linear(64, 64), act(), torch.nn.Linear(64, 3))
    rng = np.random.default_rng(3)
    mean = rng.normal(size=85)
    std = rng.uniform(0.1, 3.0, size=85)
    path = tmp_path / "policy.yaml"
    write_policy(str(path), net, mean, std, task="push-residual", residual="step", episode_seconds=8.0,
                 header="a test policy", observation_clip=2.5)
    policy = naowalk.load_policy(str(path))
    assert (policy.observation_size, policy.action_size, policy.task, policy.residual) == (85, 3, "push-residual",
                                                                                          "step")
    assert policy.episode_seconds == 8.0
    net64 = net.double()
    worst64 = worst32 = 0.0
    for _ in range(50):
        obs = rng.normal(size=85) * 3.0
        x = torch.from_numpy(np.clip((obs - mean) / std, -2.5, 2.5))
        with torch.no_grad():
            expected64 = net64(x).numpy()
            expected32 = net.float()(x.float()).double().numpy()
            net.double()
        got = policy.evaluate(obs)
        worst64 = max(worst64, float(np.max(np.abs(got - expected64))))
        worst32 = max(worst32, float(np.max(np.abs(got - expected32))))
    assert worst64 < 1e-9, worst64
    assert worst32 < 1e-6, worst32


def test_a_bad_file_is_a_clear_error(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("format: naowalk-policy-1\ntask: push-residual\n")
    with pytest.raises(ValueError, match="bad.yaml: residual: expected a value, got nothing"):
        naowalk.load_policy(str(path))
    with pytest.raises(ValueError, match="expected an observation of 85 numbers"):
        torch.manual_seed(0)
        net = torch.nn.Sequential(torch.nn.Linear(85, 3))
        good = tmp_path / "good.yaml"
        write_policy(str(good), net, np.zeros(85), np.ones(85))
        naowalk.load_policy(str(good)).evaluate(np.zeros(84))


@pytest.mark.parametrize("residual", ["step", "step+joints", "joints"])
def test_the_policy_controller_walks_what_the_environment_walks(tmp_path, residual):
    """A policy played by C++ (run_scenario(policy=)) and the same policy acting in naowalk.Env
    (evaluated in Python each step) walk the same trajectory, bit for bit."""
    joints = naowalk.SAGITTAL_LEG_JOINTS if residual != "step" else None
    env = naowalk.Env("walk-residual", residual=residual, residual_joints=joints, episode_seconds=3.0,
                      noise="noise_ga.yaml")
    n_obs, n_act = env.observation_space.shape[0], env.action_space.shape[0]
    torch.manual_seed(11)
    net = torch.nn.Sequential(torch.nn.Linear(n_obs, 16), torch.nn.Tanh(), torch.nn.Linear(16, n_act))
    with torch.no_grad():
        net[2].weight.mul_(0.3)
    path = tmp_path / "policy.yaml"
    write_policy(str(path), net, np.zeros(n_obs), np.full(n_obs, 5.0), task="walk-residual", residual=residual,
                 episode_seconds=3.0, residual_joints=joints)
    policy = naowalk.load_policy(str(path))
    obs, _ = env.reset(seed=21)
    actions = []
    while True:
        action = policy.evaluate(obs).astype(np.float32)
        actions.append(action)
        obs, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            break
    assert np.max(np.abs(np.array(actions))) > 0.05  # the policy does act
    played = naowalk.run_scenario("forward", seed=21, seconds=3.0, noise="noise_ga.yaml", policy=str(path))
    assert played["trajectory_hash"] == "%016x" % env.world.trajectory_hash
    alone = naowalk.run_scenario("forward", seed=21, seconds=3.0, noise="noise_ga.yaml")
    assert alone["trajectory_hash"] != played["trajectory_hash"]
    with pytest.raises(ValueError, match="expected paper with a policy"):
        naowalk.run_scenario("forward", controller="stand", seconds=0.1, policy=str(path))


def test_a_gated_policy_acts_only_after_a_fast_roll_or_pitch(tmp_path):
    """With a gate, C++ plays the residual for gate_hold_s from each tick whose gyro roll or pitch
    rate exceeds its threshold, and zero otherwise: a Python loop doing the same in naowalk.Env
    walks the same trajectory bit for bit; a gate that never opens is the engine alone."""
    joints = naowalk.LEG_JOINTS
    env = naowalk.Env("walk-residual", residual="joints", residual_joints=joints, episode_seconds=3.0,
                      noise="noise_ga.yaml")
    n_obs = env.observation_space.shape[0]
    gyro = env.observation_names.index("gyro_T_radps:x")
    torch.manual_seed(3)
    net = torch.nn.Sequential(torch.nn.Linear(n_obs, len(joints)))
    with torch.no_grad():
        net[0].weight.mul_(0.2)

    def write(path, roll, pitch, hold):
        write_policy(str(path), net, np.zeros(n_obs), np.full(n_obs, 5.0), task="walk-residual", residual="joints",
                     episode_seconds=3.0, residual_joints=joints, residual_scale_rad=0.05, gate_roll_rate_radps=roll,
                     gate_pitch_rate_radps=pitch, gate_hold_s=hold)

    gated = tmp_path / "gated.yaml"
    write(gated, 0.6, 1.2, 0.1)  # the walk alone passes these now and then
    policy = naowalk.load_policy(str(gated))
    obs, _ = env.reset(seed=8)
    open_ticks, acted, idle = 0, 0, 0
    while True:
        if abs(float(obs[gyro])) > 0.6 or abs(float(obs[gyro + 1])) > 1.2:
            open_ticks = 5
        if open_ticks > 0:
            open_ticks -= 1
            action = policy.evaluate(obs).astype(np.float32)
            acted += 1
        else:
            action = np.zeros(len(joints), dtype=np.float32)
            idle += 1
        obs, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            break
    assert acted > 5 and idle > 5  # the gate opened and closed
    played = naowalk.run_scenario("forward", seed=8, seconds=3.0, noise="noise_ga.yaml", policy=str(gated))
    assert played["trajectory_hash"] == "%016x" % env.world.trajectory_hash
    shut = tmp_path / "shut.yaml"
    write(shut, 90.0, 90.0, 1.0)
    alone = naowalk.run_scenario("forward", seed=8, seconds=3.0, noise="noise_ga.yaml")
    assert naowalk.run_scenario("forward", seed=8, seconds=3.0, noise="noise_ga.yaml",
                                policy=str(shut))["trajectory_hash"] == alone["trajectory_hash"]
    bad = tmp_path / "bad.yaml"
    write(bad, 1.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="gate_hold_s: expected at least one tick"):
        naowalk.load_policy(str(bad))


def test_the_cli_takes_the_policy(tmp_path):
    """naowalk walk --policy plays it as run_scenario(policy=) does; naowalk push --policy measures
    its table; a file that is no policy is one line naming it."""
    import json
    import os
    import subprocess
    env = naowalk.Env("walk-residual", residual="step", episode_seconds=2.0)
    n_obs = env.observation_space.shape[0]
    torch.manual_seed(5)
    net = torch.nn.Sequential(torch.nn.Linear(n_obs, 8), torch.nn.Tanh(), torch.nn.Linear(8, 3))
    path = str(tmp_path / "policy.yaml")
    write_policy(path, net, np.zeros(n_obs), np.full(n_obs, 5.0), task="walk-residual", residual="step",
                 episode_seconds=2.0)
    cli = subprocess.run([os.environ["NAOWALK_CLI"], "walk", "--scenario", "forward", "--seconds", "2", "--seed", "4",
                          "--policy", path, "--quiet", "--json", "-"], capture_output=True, text=True, check=True)
    assert json.loads(cli.stdout)["trajectory_hash"] == naowalk.run_scenario(
        "forward", seed=4, seconds=2.0, policy=path)["trajectory_hash"]
    push = subprocess.run([os.environ["NAOWALK_CLI"], "push", "--params", "walk_forward", "--policy", path, "--seeds", "1",
                           "--json", "-"], capture_output=True, text=True, timeout=600)
    assert push.returncode == 0, push.stderr
    table = json.loads(push.stdout)
    assert all(side in table and table[side]["survived_ns"] < table[side]["fell_ns"]
               for side in ("front", "back", "left", "right"))
    bad = tmp_path / "bad.yaml"
    bad.write_text("format: onnx\n")
    out = subprocess.run([os.environ["NAOWALK_CLI"], "walk", "--scenario", "forward", "--policy", str(bad), "--quiet"],
                         capture_output=True, text=True)
    assert out.returncode != 0 and "bad.yaml: format: expected" in out.stderr and out.stderr.count("\n") == 1
