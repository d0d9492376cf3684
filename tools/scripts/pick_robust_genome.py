#!/usr/bin/python3
"""Re-scores the distinct per-generation best genomes of a GA history over fresh noise seeds.

The GA keeps elites without re-evaluating them, so its best fitness may be a lucky draw of 3
noisy runs. This walks every distinct best genome of history.csv over N seeds (none of them
used by the GA) and prints the speed along the scenario's objective (progress_rate: m/s, or
rad/s for a turn) and falls, most robust first: fewest falls, then highest mean speed. It writes
the winner as a full parameter file.

usage: pick_robust_genome.py HISTORY.csv BASE_PARAMS.yaml OUT.yaml [--scenario forward] [--seeds N]
                             [--first-seed S]
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run(naowalk, scenario, params, seed):
    out = subprocess.run([naowalk, "walk", "--scenario", scenario, "--params", params, "--noise",
                          os.path.join(ROOT, "configs", "noise_ga.yaml"), "--seed", str(seed), "--quiet"],
                         check=True, capture_output=True, text=True).stdout
    values = dict(line.split(": ", 1) for line in out.splitlines() if ": " in line)
    return float(values["progress_rate"]), values["fell"] == "true"


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("history")
    p.add_argument("base_params")
    p.add_argument("out")
    p.add_argument("--scenario", default="forward")
    p.add_argument("--seeds", type=int, default=10)
    p.add_argument("--first-seed", type=int, default=5001)
    p.add_argument("--naowalk", default=os.path.join(ROOT, "build", "tools", "naowalk"))
    a = p.parse_args()
    with open(a.history) as f:
        rows = list(csv.DictReader(f))
    # The genome: every column but the fitness statistics and the metric statistics
    # (best.<metric>, median.<metric>, mean.<metric>; parameter names never hold a dot).
    names = [c for c in rows[0].keys()
             if c not in ("generation", "best", "mean", "worst", "evaluations") and "." not in c]
    genomes = []
    for r in rows:
        g = tuple(r[n] for n in names)
        if g not in [x[1] for x in genomes]:
            genomes.append((int(r["generation"]), g, float(r["best"])))
    base = open(a.base_params).read().splitlines()
    results = []
    for generation, genome, fitness in genomes:
        lines = [l for l in base if l.split(":")[0] not in names] + [f"{n}: {v}" for n, v in zip(names, genome)]
        fd, path = tempfile.mkstemp(suffix=".yaml")
        with os.fdopen(fd, "w") as f:
            f.write("\n".join(lines) + "\n")
        runs = [run(a.naowalk, a.scenario, path, a.first_seed + i) for i in range(a.seeds)]
        speeds = [s for s, _ in runs]
        falls = sum(1 for _, fell in runs if fell)
        results.append((falls, -sum(speeds) / len(speeds), min(speeds), generation, fitness, lines))
        print(f"generation {generation:4d}  ga_fitness {fitness:8.4f}  mean {sum(speeds)/len(speeds):.4f}  "
              f"min {min(speeds):.4f}  falls {falls}/{a.seeds}", flush=True)
        os.unlink(path)
    results.sort(key=lambda r: (r[0], r[1]))
    best = results[0]
    with open(a.out, "w") as f:
        f.write(f"# GA ({a.history}) best of generation {best[3]}, the most robust of the run's distinct\n"
                f"# per-generation bests on {a.scenario} over {a.seeds} fresh noise seeds from {a.first_seed}"
                f" (tools/scripts/pick_robust_genome.py)\n")
        f.write("\n".join(best[5]) + "\n")
    print(f"picked generation {best[3]}: falls {best[0]}/{a.seeds}, mean {-best[1]:.4f} -> {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
