#!/usr/bin/python3
"""Checks what `tools/scripts/plot.py ga` draws, on the figure itself (save() is intercepted):
the speed view plots the history's best.speed_x_mps, median.speed_x_mps and mean.fell (as %),
never the fitness with its fall penalty; --fitness and an old history (no speed columns)
plot best, mean and worst fitness. Usage: python3 plot_ga_test.py (exit 1 on a failure)."""

import argparse
import contextlib
import csv
import io
import math
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tools", "scripts"))
import plot  # noqa: E402

SPEED = os.path.join(HERE, "ga_history_speed.csv")
OLD = os.path.join(ROOT, "docs", "ga_forward_history.csv")
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print(f"FAIL: {what}")


def column(path, name):
    with open(path, newline="") as f:
        return [float(r[name]) if r[name] else math.nan for r in csv.DictReader(f)]


def same(a, b):
    return len(a) == len(b) and all((math.isnan(x) and math.isnan(y)) or x == y for x, y in zip(a, b))


def draw(path, fitness=False):
    """The figure plot_ga makes for `path`, and what it printed on stderr."""
    figures = []
    saved = plot.save
    plot.save = lambda fig, out: figures.append(fig)
    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err):
            plot.plot_ga(argparse.Namespace(csv=path, out="unused.png", fitness=fitness, fitness_unit="-"))
    finally:
        plot.save = saved
    return figures[0], err.getvalue()


def lines_by_label(ax):
    return {line.get_label().split(" (")[0]: list(line.get_ydata()) for line in ax.get_lines()}


# The speed view: the history's speed and fall columns, in m/s and %, and the evaluations axis.
fig, err = draw(SPEED)
speed_ax, fall_ax = fig.axes[0], fig.axes[1]
lines = lines_by_label(speed_ax)
check(same(lines.get("best candidate", []), column(SPEED, "best.speed_x_mps")), "best line is best.speed_x_mps")
check(same(lines.get("median candidate", []), column(SPEED, "median.speed_x_mps")),
      "median line is median.speed_x_mps")
heights = [bar.get_height() for bar in fall_ax.patches]
check(same(heights, [100.0 * f for f in column(SPEED, "mean.fell")]), "fall bars are 100 * mean.fell")
check(speed_ax.get_ylim()[1] < 5.0, f"speed axis reaches {speed_ax.get_ylim()[1]}: fitness drawn?")
check(any("evaluations" in a.get_xlabel() for a in fig.axes + speed_ax.child_axes),
      "no evaluations axis")
check(err == "", f"speed view printed: {err}")

# An empty metric field (a generation resumed from a version 1 checkpoint) is a gap, not an error.
with tempfile.TemporaryDirectory() as tmp:
    with open(SPEED) as f:
        rows = list(csv.reader(f))
    i = rows[0].index("best.speed_x_mps")
    rows[1][i] = ""
    gap = os.path.join(tmp, "gap.csv")
    with open(gap, "w", newline="") as f:
        csv.writer(f).writerows(rows)
    fig, _ = draw(gap)
    check(math.isnan(lines_by_label(fig.axes[0])["best candidate"][0]), "empty field is not a gap")

# --fitness, and an old history without the speed columns: the fitness view, with a note.
for path, fitness, note in ((SPEED, True, False), (OLD, False, True)):
    fig, err = draw(path, fitness)
    lines = lines_by_label(fig.axes[0])
    for name in ("best", "mean", "worst"):
        check(same(lines.get(name, []), column(path, name)), f"{os.path.basename(path)}: {name} fitness line")
    check(("has no columns best.speed_x_mps" in err) == note, f"{os.path.basename(path)}: note on stderr: {err!r}")

if failures:
    print(f"plot_ga_test: {len(failures)} failure(s)")
    sys.exit(1)
print("plot_ga_test: all checks passed")
