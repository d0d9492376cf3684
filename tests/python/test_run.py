"""The run task: naowalk.Env("run") and the C++ player walk alike, the trainer's linear policy is
what C++ evaluates, and the trainer is deterministic for any thread count and across a resume."""
import importlib.util
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import naowalk
from naowalk.policy import write_task_policy

TRAIN = os.path.join(os.environ["NAOWALK_SOURCE_DIR"], "tools", "python", "examples", "train_run.py")


def trainer():
    spec = importlib.util.spec_from_file_location("train_run", TRAIN)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def initial_policy(tmp_path, **settings):
    t = trainer()
    env = naowalk.Env("run", **settings)
    layout = t.Layout(env.observation_names, env.action_names)
    path = str(tmp_path / "run.yaml")
    base = {row["name"]: row["default"] for row in naowalk.env.RUN_SETTINGS.values()}
    base.update(settings)
    t.write_policy(path, layout, t.initial_genes(), base, "test")
    return path, layout, t


def test_the_run_env_observes_what_an_agent_perceives_and_moves_18_joints():
    env = naowalk.Env("run")
    assert env.action_space.shape == (18,)
    assert "LHipYawPitch" not in env.action_names and "HeadYaw" not in env.action_names
    names = env.observation_names
    assert len(names) == env.observation_space.shape[0] == 67
    # Nothing of the ground truth: joints, IMU, feet and the clock only.
    assert all(n.split(":")[0] in ("joint_angle_rad", "joint_rate_radps", "gyro_T_radps", "accel_T_mps2",
                                   "foot_contact", "foot_force_n", "foot_force_point_m", "clock", "ramp")
               for n in names), names
    obs, _ = env.reset(seed=3)
    assert obs[-1] == 0.0 and obs[-4] == 1.0  # the ramp starts at 0, cos(phase) at 1


def test_env_and_the_cpp_player_walk_bit_for_bit_alike(tmp_path):
    path, _, _ = initial_policy(tmp_path, stride_period_s=0.32)
    policy = naowalk.load_policy(path)
    assert policy.task == "run" and policy.format_version == 2
    env = naowalk.Env("run", episode_seconds=2.0, noise="noise_ga.yaml", stride_period_s=0.32)
    obs, _ = env.reset(seed=11)
    done = False
    while not done:
        action = policy.evaluate(obs.astype(np.float64)).astype(np.float32)
        obs, _, terminated, truncated, info = env.step(action)
        done = terminated or truncated
    played = naowalk.run_scenario("run", policy=path, seconds=2.0, seed=11, noise="noise_ga.yaml")
    assert "%016x" % env.world.trajectory_hash == played["trajectory_hash"]
    assert abs(info["distance_x_m"] - played["distance_x_m"]) < 1e-9


def test_the_cpp_policy_is_the_trainers_linear_layer(tmp_path):
    path, layout, t = initial_policy(tmp_path)
    genes = np.random.default_rng(5).normal(0, 0.2, t.GENES)
    base = {row["name"]: row["default"] for row in naowalk.env.RUN_SETTINGS.values()}
    t.write_policy(path, layout, genes, base, "random genes")
    played = naowalk.load_policy(path).task_settings
    assert played["stride_period_s"] == pytest.approx(t.settings_of(genes, base)["stride_period_s"])
    w, b = layout.weights(genes)
    policy = naowalk.load_policy(path)
    for obs in np.random.default_rng(6).normal(0, 1, (5, w.shape[1])):
        np.testing.assert_allclose(policy.evaluate(obs), w @ obs + b, rtol=0, atol=1e-12)


def test_the_trainers_policy_is_mirror_symmetric(tmp_path):
    _, layout, t = initial_policy(tmp_path)
    genes = np.random.default_rng(8).normal(0, 0.3, t.GENES)
    w, b = layout.weights(genes)
    obs = {name: i for i, name in enumerate(naowalk.Env("run").observation_names)}
    # At phase phi the right side does what the left did at phi + pi, mirrored.
    for phi in np.linspace(0, 2 * np.pi, 7):
        def at(p):
            x = np.zeros(w.shape[1])
            x[obs["clock:sin_phase"]], x[obs["clock:cos_phase"]] = np.sin(p), np.cos(p)
            x[obs["clock:sin_2phase"]], x[obs["clock:cos_2phase"]] = np.sin(2 * p), np.cos(2 * p)
            return w @ x + b
        now, later = at(phi), at(phi + np.pi)
        for joint in t.LEFT_JOINTS:
            right = "R" + joint[1:]
            assert now[layout.act[right]] == pytest.approx(t.MIRROR_SIGN[joint[1:]] * later[layout.act[joint]],
                                                           abs=1e-12)


def test_bad_run_settings_are_refused_with_the_key():
    with pytest.raises(ValueError, match="stride_period_s: expected a number in \\[0.08, 2\\] s, got 0"):
        naowalk.Env("run", stride_period_s=0.0)
    with pytest.raises(TypeError, match="ramp_s: expected it with task='run' only"):
        naowalk.Env("walk-residual", ramp_s=0.3)
    with pytest.raises(ValueError, match="residual: expected joints for run"):
        naowalk.Env("run", residual="step")


def test_training_is_deterministic_for_any_threads_and_resumes_exactly(tmp_path):
    common = ["--population", "4", "--episodes", "1", "--seconds", "1", "--validate-every", "1"]

    def train(out, generations, *extra):
        subprocess.run([sys.executable, TRAIN, "--generations", str(generations), *common, "--out", str(tmp_path / out),
                        *extra], check=True, capture_output=True)

    train("a", 2, "--threads", "2")
    train("b", 1, "--threads", "1")
    train("b", 2, "--threads", "1", "--resume")
    train("c", 2, "--threads", "3")
    for name in ("curve.csv", "policy.yaml"):
        a = (tmp_path / "a" / name).read_bytes()
        assert a == (tmp_path / "b" / name).read_bytes(), name
        assert a == (tmp_path / "c" / name).read_bytes(), name
    rows = (tmp_path / "a" / "curve.csv").read_text().splitlines()
    assert len(rows) == 3 and rows[0].startswith("generation,episodes,steps")
    assert (tmp_path / "a" / "curve.png").exists()
    walk = subprocess.run([os.environ["NAOWALK_CLI"], "walk", "--scenario", "run", "--seconds", "1", "--policy",
                           str(tmp_path / "a" / "policy.yaml"), "--quiet", "--json", "-"], capture_output=True,
                          text=True, check=True)
    played = naowalk.run_scenario("run", policy=str(tmp_path / "a" / "policy.yaml"), seconds=1.0)
    assert json.loads(walk.stdout)["trajectory_hash"] == played["trajectory_hash"]
