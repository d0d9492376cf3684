"""The learning examples in short: a PPO iteration, and the push-residual trainer (skipped, with the reason,
without PyTorch)."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import naowalk

torch = pytest.importorskip("torch", reason="PyTorch (Debian python3-torch) is not installed: the PPO example "
                                            "is not run")

SCRIPT = os.path.join(os.environ["NAOWALK_SOURCE_DIR"], "tools", "python", "examples", "ppo_walk.py")


def test_one_short_ppo_iteration(tmp_path):
    subprocess.run([sys.executable, SCRIPT, "--iterations", "1", "--envs", "2", "--steps-per-env", "16",
                    "--episode-seconds", "0.2", "--eval-seeds", "1", "--eval-seconds", "0.4", "--out", str(tmp_path)],
                   check=True)
    result = json.loads((tmp_path / "result.json").read_text())
    assert result["engine_alone_speed_mps"] > 0
    assert (tmp_path / "curve.csv").exists() and (tmp_path / "policy.pt").exists()


TRAIN = os.path.join(os.environ["NAOWALK_SOURCE_DIR"], "tools", "python", "examples", "train_push_residual.py")


def test_push_residual_training_is_deterministic_for_any_threads_resumes_exactly_and_plays_in_the_cli(tmp_path):
    common = ["--directions", "2", "--top", "1", "--episodes", "2", "--episode-seconds", "3"]

    def train(out, iterations, *extra):
        subprocess.run([sys.executable, TRAIN, "--iterations", str(iterations), *common, "--out", str(tmp_path / out),
                        *extra], check=True)

    train("a", 2)
    train("b", 1, "--threads", "1")
    train("b", 2, "--resume")
    train("c", 2, "--threads", "3")
    for name in ("curve.csv", "policy.yaml"):
        a = (tmp_path / "a" / name).read_bytes()
        assert a == (tmp_path / "b" / name).read_bytes(), name
        assert a == (tmp_path / "c" / name).read_bytes(), name
    assert (tmp_path / "a" / "curve.png").exists()
    # The search moved the weights: the policy is not the zero residual it started as.
    policy = naowalk.load_policy(str(tmp_path / "a" / "policy.yaml"))
    assert policy.action_size == 10
    assert np.any(policy.evaluate(np.linspace(-1.0, 1.0, policy.observation_size)) != 0.0)
    walk = subprocess.run([os.environ["NAOWALK_CLI"], "walk", "--scenario", "forward", "--seconds", "2", "--policy",
                           str(tmp_path / "a" / "policy.yaml"), "--quiet", "--json", "-"], capture_output=True,
                          text=True, check=True)
    assert json.loads(walk.stdout)["status"] == "ok"


def test_push_residual_split_policy_is_the_trained_one_mirror_symmetric_and_deterministic(tmp_path):
    common = ["--iterations", "2", "--split-after", "1", "--directions", "2", "--top", "1", "--episodes", "2",
              "--episode-seconds", "3"]
    for out, threads in (("a", "1"), ("b", "2")):
        subprocess.run([sys.executable, TRAIN, *common, "--threads", threads, "--out", str(tmp_path / out)],
                       check=True)
    assert (tmp_path / "a" / "policy.yaml").read_bytes() == (tmp_path / "b" / "policy.yaml").read_bytes()
    sys.path.insert(0, os.path.dirname(TRAIN))
    import train_push_residual as trainer
    state = np.load(str(tmp_path / "a" / "checkpoint.npz"))
    weights = state["weights"]
    assert weights.shape == (10, 2 * 85)
    # The split weights differ from a linear policy's [W, -W]: the second iteration moved them apart.
    assert np.abs(weights[:, :85] + weights[:, 85:]).max() > 0.0
    policy = naowalk.load_policy(str(tmp_path / "a" / "policy.yaml"))
    normaliser = trainer.Normaliser(85)
    normaliser.count, normaliser.sum, normaliser.sum_sq = float(state["norm_count"]), state["norm_sum"], \
        state["norm_sum_sq"]
    mean, std = normaliser.frozen()
    rng = np.random.default_rng(7)
    env = naowalk.Env("push-residual", residual="joints", residual_joints=naowalk.LEG_JOINTS)
    mirror_obs = trainer.mirror_matrix(list(env.observation_names), trainer.MIRRORED_FEATURES)
    mirror_act = trainer.mirror_matrix(list(env.action_names), trainer.MIRRORED_JOINTS)
    for _ in range(5):
        obs = mean + 2.0 * std * rng.standard_normal(85)
        normalised = np.clip((obs - mean) / std, -trainer.CLIP, trainer.CLIP)
        action = weights @ trainer.split_features(normalised)
        # The C++ evaluation of the file is the trainer's, to float32 rounding.
        np.testing.assert_allclose(policy.evaluate(obs), action, atol=1e-6)
        # Mirror symmetry: the mirrored state gets the mirrored action.
        np.testing.assert_allclose(weights @ trainer.split_features(mirror_obs @ normalised), mirror_act @ action,
                                   atol=1e-12)
