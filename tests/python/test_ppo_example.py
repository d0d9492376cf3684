"""One short iteration of the PPO example (skipped, with the reason, without PyTorch)."""
import json
import os
import subprocess
import sys

import pytest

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


def test_push_residual_training_is_deterministic_resumes_exactly_and_plays_in_the_cli(tmp_path):
    common = ["--envs", "2", "--episode-seconds", "6"]
    subprocess.run([sys.executable, TRAIN, "--iterations", "2", *common, "--out", str(tmp_path / "a")], check=True)
    subprocess.run([sys.executable, TRAIN, "--iterations", "1", *common, "--out", str(tmp_path / "b")], check=True)
    subprocess.run([sys.executable, TRAIN, "--iterations", "2", *common, "--out", str(tmp_path / "b"), "--resume"],
                   check=True)
    for name in ("curve.csv", "policy.yaml"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes(), name
    assert (tmp_path / "a" / "curve.png").exists()
    walk = subprocess.run([os.environ["NAOWALK_CLI"], "walk", "--scenario", "forward", "--seconds", "2", "--policy",
                           str(tmp_path / "a" / "policy.yaml"), "--quiet", "--json", "-"], capture_output=True,
                          text=True, check=True)
    assert json.loads(walk.stdout)["status"] == "ok"
