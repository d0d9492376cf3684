#!/usr/bin/python3
"""Checks what `tools/scripts/plot.py walk` draws in its top view, on the figure itself (save() is
intercepted), for the sample log walk.csv (a real "naowalk walk --log" run, world frame): the
paths are the log's world-frame columns, each foot is drawn once per stance (not once per row),
every footprint lies beside the true COM path, and the title says "world frame". Usage:
python3 plot_walk_test.py (exit 1 on a failure)."""

import argparse
import csv
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tools", "scripts"))
import plot  # noqa: E402

WALK = os.path.join(HERE, "walk.csv")
# A footprint's centre lies beside the COM: half the foot separation (0.055 m) plus the COM's
# sideways sway and the step length ahead of or behind the nearest COM sample.
FOOT_TO_COM_M = 0.15
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print(f"FAIL: {what}")


def column(name):
    with open(WALK, newline="") as f:
        return [float(r[name]) for r in csv.DictReader(f)]


figures = []
saved = plot.save
plot.save = lambda fig, out: figures.append(fig)
try:
    plot.plot_walk(argparse.Namespace(csv=WALK, out_prefix="unused", joint=None))
finally:
    plot.save = saved
top = figures[0].axes[0]
check("world frame" in top.get_title(), f"top view title: {top.get_title()!r}")

lines = {line.get_label(): line for line in top.get_lines()}
for label, key in (("whole-body COM, true", "com_true"), ("pelvis estimate", "pelvis_est"),
                   ("ZMP measured", "zmp_meas")):
    line = lines.get(label)
    check(line is not None and list(line.get_xdata()) == column(f"{key}_x")
          and list(line.get_ydata()) == column(f"{key}_y"), f"{label}: the {key}_x/y columns")

com = list(zip(column("com_true_x"), column("com_true_y")))
support = column("support")
stances = {side: sum(1 for i, s in enumerate(support)
                     if s in (side, -1) and (i == 0 or support[i - 1] not in (side, -1)))
           for side in (0, 1)}
footprints = {0: [], 1: []}
side = None
for patch in top.patches:
    label = patch.get_label()
    side = 0 if label == "left foot" else 1 if label == "right foot" else side
    footprints[side].append(patch.get_xy()[:4].mean(axis=0))
for side in (0, 1):
    check(len(footprints[side]) == stances[side],
          f"foot {side}: {len(footprints[side])} footprints for {stances[side]} stances")
    for x, y in footprints[side]:
        distance = min(math.hypot(x - cx, y - cy) for cx, cy in com)
        check(distance < FOOT_TO_COM_M, f"foot {side} footprint at ({x:.3f}, {y:.3f}) is "
              f"{distance:.3f} m from the COM path")

if failures:
    print(f"plot_walk_test: {len(failures)} failure(s)")
    sys.exit(1)
print("plot_walk_test: all checks passed")
