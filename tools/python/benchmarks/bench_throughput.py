#!/usr/bin/python3
"""Throughput of the forward walk: C++ closed loop vs naowalk.Env vs naowalk.VectorEnv.

    /usr/bin/python3 tools/python/benchmarks/bench_throughput.py [--steps N] [--envs N] [--repeats R]

Prints steps (0.02 s ticks) per second, each the best of R repeats in this one run, and the
ratios the README quotes. Every row walks the same forward scenario with configs/walk_forward.yaml
(walk-residual with a zero residual is the paper's closed loop bit for bit).
"""
import argparse
import os
import sys
import time

import numpy as np

import naowalk


def best_rate(run, steps, repeats):
    best = 0.0
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        best = max(best, steps / (time.perf_counter() - start))
    return best


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=2500, help="ticks per measurement (default 2500 = 50 s)")
    parser.add_argument("--envs", type=int, default=16, help="environments of the VectorEnv rows (default 16)")
    parser.add_argument("--repeats", type=int, default=3, help="measurements per row, best kept (default 3)")
    args = parser.parse_args()
    steps, repeats, n = args.steps, args.repeats, args.envs
    episode = 10.0

    # C++ closed loop (tools/loop/closed_loop.h): ClosedLoop::Run in one call, GIL released.
    seconds = steps * 0.02
    cpp_loop = best_rate(lambda: naowalk.run_scenario("forward", params="walk_forward.yaml", seconds=seconds),
                         steps, repeats)

    # The same walk through the C++ environment without Python per step.
    env = naowalk.Env("walk-residual", episode_seconds=episode)
    env.reset(seed=1)
    cpp_env = best_rate(lambda: env._core.run_zero_action_steps(steps), steps, repeats)

    # naowalk.Env, one Python step() per tick.
    zeros = np.zeros(22, np.float32)

    def python_env():
        env.reset(seed=1)
        for _ in range(steps):
            _, _, terminated, truncated, _ = env.step(zeros)
            if terminated or truncated:
                env.reset()

    python_rate = best_rate(python_env, steps, repeats)

    rows = [("C++ closed loop (ClosedLoop::Run)", cpp_loop), ("C++ environment, no Python", cpp_env),
            ("naowalk.Env (Python step per tick)", python_rate)]
    vector_rates = {}
    for threads in (1, 2):
        vec = naowalk.VectorEnv(n, "walk-residual", threads=threads, episode_seconds=episode)
        vec.reset(seed=1)
        actions = np.zeros((n, 22), np.float32)
        batches = max(1, steps // n)

        def vector_env():
            for _ in range(batches):
                vec.step(actions)

        vector_rates[threads] = best_rate(vector_env, batches * n, repeats)
        rows.append(("naowalk.VectorEnv(%d), %d thread%s" % (n, threads, "s" if threads > 1 else ""),
                     vector_rates[threads]))

    print("forward walk, %d steps per measurement, best of %d, %d cores" % (steps, repeats, os.cpu_count()))
    print("| %-40s | %12s | %9s |" % ("loop", "steps/s", "vs C++"))
    print("|%s|%s|%s|" % ("-" * 42, "-" * 14, "-" * 11))
    for name, rate in rows:
        print("| %-40s | %12.0f | %8.3fx |" % (name, rate, rate / cpp_loop))
    print()
    print("Python cost over the C++ loop: Env %+.1f%%, VectorEnv(1 thread) %+.1f%%" %
          (100.0 * (cpp_loop / python_rate - 1.0), 100.0 * (cpp_loop / vector_rates[1] - 1.0)))
    print("VectorEnv speed-up, 2 threads over 1: %.2fx" % (vector_rates[2] / vector_rates[1]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
