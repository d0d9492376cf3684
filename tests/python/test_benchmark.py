"""The throughput benchmark runs (tiny counts; no timing is asserted)."""
import os
import subprocess
import sys

SCRIPT = os.path.join(os.environ["NAOWALK_SOURCE_DIR"], "tools", "python", "benchmarks", "bench_throughput.py")


def test_benchmark_prints_its_table():
    out = subprocess.run([sys.executable, SCRIPT, "--steps", "20", "--envs", "2", "--repeats", "1"], check=True,
                         capture_output=True, text=True).stdout
    for row in ("C++ closed loop", "naowalk.Env", "VectorEnv(2), 1 thread", "VectorEnv(2), 2 threads", "speed-up"):
        assert row in out, out
