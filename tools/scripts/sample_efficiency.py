#!/usr/bin/python3
"""Sample efficiency of optimiser runs: how many walks (and how much wall time) each run needed
before its best candidate walks a target speed, validated afresh.

For every G-th generation of each run (and its last), the generation's best genome, on top of
the run's base parameters, walks the run's scenario over fresh noise seeds (not the ones the
optimiser saw). The first generation whose validated mean reaches the target with no fall is
the run's cost: its evaluations, and the wall time they took at the run's measured throughput.

usage: tools/scripts/sample_efficiency.py RUN_DIR... [--target 0.805] [--seeds 20] [--first-seed 1001]
                                  [--every 10] [--naowalk build/tools/naowalk] [--csv OUT.csv]
  RUN_DIR is a `naowalk optimize --out` directory (history.csv, effective.yaml, summary.json).
  Prints a markdown table; --csv also writes every validated generation.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

try:
    import yaml
except ModuleNotFoundError as missing:  # another python3 first on PATH (pyenv, conda, a venv)
    print(f"sample_efficiency.py: expected Python's {missing.name} module (Debian python3-yaml), got none in "
          f"{sys.executable}; run /usr/bin/python3 {sys.argv[0]} ...", file=sys.stderr)
    sys.exit(2)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # source tree or <prefix>/share/naowalk


def default_naowalk():
    """The build tree's naowalk, else the installed one beside this share/naowalk, else PATH's."""
    for candidate in (os.path.join(ROOT, "build/tools/naowalk"), os.path.join(ROOT, "../../bin/naowalk")):
        if os.access(candidate, os.X_OK):
            return os.path.normpath(candidate)
    return "naowalk"


def fail(message):
    sys.exit(f"sample_efficiency: {message}")


def read_run(run_dir):
    paths = {name: os.path.join(run_dir, name) for name in ("history.csv", "effective.yaml", "summary.json")}
    for name, path in paths.items():
        if not os.path.isfile(path):
            fail(f"{run_dir}: expected {name} of a `naowalk optimize --out` run, found none")
    with open(paths["history.csv"], newline="") as f:
        history = list(csv.DictReader(f))
    if not history or "evaluations" not in history[0]:
        fail(f"{paths['history.csv']}: expected rows with an 'evaluations' column")
    columns = list(history[0].keys())
    first_gene = columns.index("evaluations") + 1
    genes = [c for c in columns[first_gene:] if "." not in c]
    with open(paths["effective.yaml"]) as f:
        effective = yaml.safe_load(f)
    if not isinstance(effective, dict) or "base_params" not in effective:
        fail(f"{paths['effective.yaml']}: expected a 'base_params' map")
    with open(paths["summary.json"]) as f:
        summary = json.load(f)
    return history, genes, effective, summary


def validate(naowalk, params, scenario, noise, seeds, first_seed):
    """Mean and minimum speed and falls of `params` over `seeds` fresh noise seeds."""
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
        yaml.safe_dump(params, f)
        path = f.name
    speeds, falls = [], 0
    try:
        for seed in range(first_seed, first_seed + seeds):
            out = subprocess.run([naowalk, "walk", "--scenario", scenario, "--params", path, "--noise", noise,
                                  "--seed", str(seed), "--quiet"], capture_output=True, text=True)
            if out.returncode != 0:
                fail(f"naowalk walk failed on {path}: {out.stderr.strip()}")
            values = dict(line.split(": ", 1) for line in out.stdout.splitlines() if ": " in line)
            speeds.append(float(values["mean_speed_x_mps"]))
            falls += values["fell"].strip() == "true"
    finally:
        os.unlink(path)
    return sum(speeds) / len(speeds), min(speeds), falls


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--target", type=float, default=0.805, help="validated mean speed to reach (m/s)")
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--first-seed", type=int, default=1001)
    ap.add_argument("--every", type=int, default=10, help="validate every N-th generation")
    ap.add_argument("--noise", default=os.path.join(ROOT, "configs/noise_ga.yaml"))
    ap.add_argument("--naowalk", default=default_naowalk())
    ap.add_argument("--csv", help="write every validated generation here")
    a = ap.parse_args()
    if a.every < 1 or a.seeds < 1:
        fail(f"--every and --seeds: expected positive integers, got {a.every} and {a.seeds}")
    rows = []
    print(f"| Run | Algorithm | Walks per candidate | Walks to a validated {a.target} m/s | Wall time (s) | "
          f"Best validated (m/s, falls/{a.seeds}) | Walks in the run |")
    print("|---|---|---|---|---|---|---|")
    for run in a.runs:
        history, genes, effective, summary = read_run(run)
        throughput = summary.get("evaluations_per_second") or 0.0
        picks = list(range(a.every - 1, len(history), a.every))
        if len(history) - 1 not in picks:
            picks.append(len(history) - 1)
        reached, best = None, None
        for i in picks:
            row = history[i]
            params = dict(effective["base_params"])
            params.update({g: float(row[g]) for g in genes})
            mean, low, falls = validate(a.naowalk, params, effective["scenario"], a.noise, a.seeds, a.first_seed)
            evaluations = int(row["evaluations"])
            rows.append({"run": run, "generation": row["generation"], "evaluations": evaluations,
                         "mean_speed_x_mps": mean, "min_speed_x_mps": low, "falls": falls})
            if falls == 0 and (best is None or mean > best[0]):
                best = (mean, falls)
            if reached is None and falls == 0 and mean >= a.target:
                reached = evaluations
        cost = str(reached) if reached is not None else "not reached"
        wall = f"{reached / throughput:.0f}" if reached is not None and throughput > 0 else "-"
        best_text = f"{best[0]:.3f}, 0" if best else "none without falls"
        print(f"| {run} | {summary.get('algorithm', '?')} | {summary.get('evaluations_per_candidate', '?')} | "
              f"{cost} | {wall} | {best_text} | {summary.get('evaluations', '?')} |")
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)


if __name__ == "__main__":
    main()
