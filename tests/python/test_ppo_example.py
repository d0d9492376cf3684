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
