#!/usr/bin/python3
"""Plots naowalk CSV logs to PNG files (matplotlib, Agg backend: no display needed).

Subcommands:
  lqg  --csv F --out PNG         state estimator (t, truth, measured, estimate) or
                                 controller in noise (t, reference, output, control);
                                 the kind is detected from the header.
  walk --csv F --out-prefix P    P_topview.png (COM, ZMP, footsteps seen from above, world
       [--joint NAME]            frame), P_timeseries.png (COM and ZMP x, y against time) and,
                                 with --joint, P_joint.png (q_target_NAME and q_NAME against
                                 time). A log from a naowalk that wrote the odometry frame (no
                                 odom_to_world_* columns) is refused: re-run the walk.
  ga   --csv F --out PNG         per generation of a "naowalk optimize" history.csv: forward
       [--fitness]               speed of the best and the median candidate (best.speed_x_mps,
                                 median.speed_x_mps), the share of walks that fell (mean.fell)
                                 and the evaluations so far on the top axis. --fitness draws the
                                 raw fitness instead (best, mean, worst, with the +100 fall
                                 penalty); so does a history without the speed columns (from a
                                 naowalk before they existed), with a note on stderr.

All logs use SI units: seconds, metres, radians (joint angles are drawn in degrees).
Exit status: 0 on success, 2 on bad arguments, a missing or unreadable file, a missing
column or a non-numeric value (the message names the file and the column).
"""

import argparse
import csv
import math
import os
import sys

try:
    import matplotlib
    import numpy as np
except ModuleNotFoundError as missing:  # another python3 first on PATH (pyenv, conda, a venv)
    print(f"plot.py: expected Python's {missing.name} module (Debian python3-matplotlib, python3-numpy), got none in "
          f"{sys.executable}; run /usr/bin/python3 {sys.argv[0]} ...", file=sys.stderr)
    sys.exit(2)

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
from matplotlib.patches import Polygon  # noqa: E402

# Nao foot sole drawn at each footstep, metres (length along the foot yaw, width across).
FOOT_LENGTH_M = 0.16
FOOT_WIDTH_M = 0.08
# Figure resolution: 120 dpi keeps labels readable and files around 100 kB.
DPI = 120

ESTIMATOR_COLUMNS = ("t", "truth", "measured", "estimate")
CONTROLLER_COLUMNS = ("t", "reference", "output", "control")
# The run log's columns (tools/loop/run_log.h), all positions in the world frame.
WALK_COLUMNS = ("t", "phase", "pelvis_ref_x", "pelvis_ref_y", "pelvis_est_x", "pelvis_est_y",
                "com_true_x", "com_true_y", "zmp_ref_x", "zmp_ref_y", "zmp_meas_x",
                "zmp_meas_y", "lfoot_x", "lfoot_y", "lfoot_yaw", "rfoot_x", "rfoot_y",
                "rfoot_yaw", "support")
# Written since the feet, pelvis and ZMP columns are in the world frame.
WALK_FRAME_COLUMN = "odom_to_world_x"
GA_COLUMNS = ("generation", "best", "mean", "worst")
GA_SPEED_COLUMNS = ("generation", "best.speed_x_mps", "median.speed_x_mps", "mean.fell")


class PlotError(Exception):
    """A user-facing error: printed as one line, exit status 2."""


class Log:
    """A CSV file as named columns of strings; `numbers(name)` converts one column."""

    def __init__(self, path):
        self.path = path
        try:
            with open(path, newline="") as f:
                rows = list(csv.reader(f))
        except OSError as e:
            raise PlotError(f"{path}: cannot read: {e.strerror}") from None
        rows = [row for row in rows if row and not row[0].startswith("#")]
        if not rows:
            raise PlotError(f"{path}: expected a CSV header line, got an empty file")
        self.header = [name.strip() for name in rows[0]]
        self.rows = rows[1:]
        if not self.rows:
            raise PlotError(f"{path}: expected at least one data row after the header")
        self.index = {name: i for i, name in enumerate(self.header)}

    def has(self, *names):
        return all(name in self.index for name in names)

    def require(self, *names):
        missing = [name for name in names if name not in self.index]
        if missing:
            raise PlotError(f"{self.path}: missing column{'s' if len(missing) > 1 else ''} "
                            f"{', '.join(missing)} (header has: {', '.join(self.header)})")

    def strings(self, name):
        self.require(name)
        i = self.index[name]
        out = []
        for line, row in enumerate(self.rows, start=2):
            if i >= len(row):
                raise PlotError(f"{self.path}: line {line}: column {name}: expected a value, "
                                f"got a row of {len(row)} fields")
            out.append(row[i].strip())
        return out

    def numbers(self, name, empty_is_nan=False):
        """The column as floats; with empty_is_nan an empty field (a generation resumed from
        an older checkpoint has no metrics) reads as NaN, a gap in the plot."""
        out = []
        for line, text in enumerate(self.strings(name), start=2):
            if empty_is_nan and not text:
                out.append(math.nan)
                continue
            try:
                out.append(float(text))
            except ValueError:
                raise PlotError(f"{self.path}: line {line}: column {name}: expected a number, "
                                f"got \"{text}\"") from None
        return out


def save(fig, path):
    directory = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(directory):
        raise PlotError(f"{path}: cannot write: directory {directory} does not exist")
    fig.tight_layout()
    try:
        fig.savefig(path, dpi=DPI)
    except OSError as e:
        raise PlotError(f"{path}: cannot write: {e.strerror}") from None
    finally:
        plt.close(fig)
    print(f"wrote {path}")


def plot_lqg(args):
    log = Log(args.csv)
    if log.has(*ESTIMATOR_COLUMNS):
        t = log.numbers("t")
        truth, measured, estimate = (log.numbers(c) for c in ESTIMATOR_COLUMNS[1:])
        fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True,
                                          gridspec_kw={"height_ratios": [2, 1]})
        top.plot(t, measured, ".", ms=3, color="0.6", label="measured")
        top.plot(t, truth, "k-", lw=1.5, label="truth")
        top.plot(t, estimate, "-", color="tab:blue", lw=1.5, label="estimate")
        top.set_ylabel(f"state [{args.state_unit}]")
        top.set_title("State estimator")
        top.legend(loc="best")
        bottom.plot(t, [m - x for m, x in zip(measured, truth)], ".", ms=3, color="0.6",
                    label="measured - truth")
        bottom.plot(t, [e - x for e, x in zip(estimate, truth)], "-", color="tab:blue",
                    label="estimate - truth")
        rms = math.sqrt(sum((e - x) ** 2 for e, x in zip(estimate, truth)) / len(t))
        bottom.set_title(f"estimate RMS error {rms:.3g} {args.state_unit}", fontsize=9)
        bottom.set_ylabel(f"error [{args.state_unit}]")
        bottom.set_xlabel("time [s]")
        bottom.legend(loc="best")
    elif log.has(*CONTROLLER_COLUMNS):
        t = log.numbers("t")
        reference, output, control = (log.numbers(c) for c in CONTROLLER_COLUMNS[1:])
        fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        top.plot(t, reference, "k--", lw=1.5, label="reference")
        top.plot(t, output, "-", color="tab:blue", lw=1.2, label="output")
        top.set_ylabel(f"output [{args.state_unit}]")
        top.set_title("Controller in noise")
        top.legend(loc="best")
        bottom.plot(t, control, "-", color="tab:red", lw=1.0)
        bottom.set_ylabel(f"control [{args.control_unit}]")
        bottom.set_xlabel("time [s]")
    else:
        raise PlotError(f"{args.csv}: expected the columns {', '.join(ESTIMATOR_COLUMNS)} "
                        f"(estimator) or {', '.join(CONTROLLER_COLUMNS)} (controller), "
                        f"header has: {', '.join(log.header)}")
    for ax in fig.axes:
        ax.grid(True, alpha=0.3)
    save(fig, args.out)


def footsteps(xs, ys, yaws, support, side):
    """One (x, y, yaw) per stance of a foot: the rows where the plan has it on the ground
    (support is `side`, or -1 for both feet) taken in runs, each drawn at its middle row. In the
    world frame a standing foot's pose moves a little from row to row as the anchor does."""
    steps, run = [], []
    for i, s in enumerate(support):
        if s in (side, -1):
            run.append(i)
        if run and (s not in (side, -1) or i == len(support) - 1):
            k = run[len(run) // 2]
            steps.append((xs[k], ys[k], yaws[k]))
            run = []
    return steps


def foot_polygon(x, y, yaw, **style):
    c, s = math.cos(yaw), math.sin(yaw)
    hx, hy = 0.5 * FOOT_LENGTH_M, 0.5 * FOOT_WIDTH_M
    corners = [(x + c * px - s * py, y + s * px + c * py)
               for px, py in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))]
    return Polygon(corners, closed=True, **style)


def double_support_spans(t, phase):
    """(start, end) times of the rows in double support: phase "DoubleSupport" (walk::ToString),
    or "ds" as older logs spelled it."""
    spans, start = [], None
    for i, p in enumerate(phase):
        double = p.lower() in ("doublesupport", "ds")
        if double and start is None:
            start = t[i]
        elif not double and start is not None:
            spans.append((start, t[i]))
            start = None
    if start is not None:
        spans.append((start, t[-1]))
    return spans


def plot_walk(args):
    log = Log(args.csv)
    if log.has("lfoot_x") and not log.has(WALK_FRAME_COLUMN):
        raise PlotError(f"{args.csv}: expected a run log with world-frame columns "
                        f"({WALK_FRAME_COLUMN}, ...), got one written by an older naowalk (feet, "
                        "pelvis and ZMP in the odometry frame): re-run the walk with --log")
    log.require(*WALK_COLUMNS)
    if args.joint:
        log.require(f"q_target_{args.joint}", f"q_{args.joint}")
    t = log.numbers("t")
    phase = log.strings("phase")
    v = {name: log.numbers(name) for name in WALK_COLUMNS if name not in ("t", "phase")}
    # (column prefix, legend label, line style, colour)
    com = [("pelvis_ref", "pelvis (hip midpoint) reference", "--", "black"),
           ("pelvis_est", "pelvis estimate", "-", "tab:blue"),
           ("com_true", "whole-body COM, true", "-", "tab:green")]
    zmp = [("zmp_ref", "ZMP reference", "--", "darkred"),
           ("zmp_meas", "ZMP measured", "-", "tab:red")]

    # Top view: footsteps under the pelvis, COM and ZMP paths, equal axes, all in the world frame.
    fig, ax = plt.subplots(figsize=(9, 5))
    for side, (foot, colour) in enumerate((("lfoot", "tab:cyan"), ("rfoot", "tab:orange"))):
        steps = footsteps(v[f"{foot}_x"], v[f"{foot}_y"], v[f"{foot}_yaw"], v["support"], side)
        for i, (x, y, yaw) in enumerate(steps):
            ax.add_patch(foot_polygon(x, y, yaw, fill=True, alpha=0.25, facecolor=colour,
                                      edgecolor=colour, lw=1.2,
                                      label=("left foot" if foot == "lfoot" else "right foot")
                                      if i == 0 else None))
    for key, label, style, colour in com + zmp:
        ax.plot(v[f"{key}_x"], v[f"{key}_y"], style, color=colour, lw=1.3, label=label)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("Walk, top view (world frame)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    save(fig, f"{args.out_prefix}_topview.png")

    # Time series: x and y of COM and ZMP, double support shaded.
    spans = double_support_spans(t, phase)
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for ax, axis in zip(axes, "xy"):
        for start, end in spans:
            ax.axvspan(start, end, color="0.9", lw=0)
        for key, label, style, colour in com + zmp:
            ax.plot(t, v[f"{key}_{axis}"], style, color=colour, lw=1.2, label=label)
        ax.set_ylabel(f"{axis} [m]")
        ax.grid(True, alpha=0.3)
    axes[0].set_title("Pelvis, COM and ZMP" + (" (grey: double support)" if spans else ""))
    axes[0].legend(loc="best", fontsize=8, ncol=2)
    axes[1].set_xlabel("time [s]")
    save(fig, f"{args.out_prefix}_timeseries.png")

    if args.joint:
        target = [math.degrees(q) for q in log.numbers(f"q_target_{args.joint}")]
        actual = [math.degrees(q) for q in log.numbers(f"q_{args.joint}")]
        fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True,
                                          gridspec_kw={"height_ratios": [2, 1]})
        top.plot(t, target, "k--", lw=1.5, label="target")
        top.plot(t, actual, "-", color="tab:blue", lw=1.2, label="measured")
        top.set_ylabel("angle [deg]")
        top.set_title(f"Joint tracking: {args.joint}")
        top.legend(loc="best")
        bottom.plot(t, [a - b for a, b in zip(actual, target)], "-", color="tab:red")
        bottom.set_ylabel("measured - target [deg]")
        bottom.set_xlabel("time [s]")
        for ax in (top, bottom):
            ax.grid(True, alpha=0.3)
        save(fig, f"{args.out_prefix}_joint.png")


def add_evaluations_axis(ax, log, generation):
    """Evaluations so far as a second x axis on top of `ax`, if the history has them."""
    if not log.has("evaluations") or len(generation) < 2:
        return
    evaluations = log.numbers("evaluations")
    if any(b <= a for a, b in zip(evaluations, evaluations[1:])):
        return  # not a cumulative count: no mapping to draw
    # Piecewise linear between generations, extended linearly past both ends.
    far = 1e9
    g = [generation[0] - far] + generation + [generation[-1] + far]
    first = (evaluations[1] - evaluations[0]) / (generation[1] - generation[0])
    last = (evaluations[-1] - evaluations[-2]) / (generation[-1] - generation[-2])
    e = [evaluations[0] - far * first] + evaluations + [evaluations[-1] + far * last]
    top = ax.secondary_xaxis("top", functions=(lambda x: np.interp(x, g, e),
                                               lambda x: np.interp(x, e, g)))
    top.set_xlabel("evaluations so far [-]")


def plot_ga_fitness(args, log):
    log.require(*GA_COLUMNS)
    generation, best, mean, worst = (log.numbers(c) for c in GA_COLUMNS)
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.fill_between(generation, worst, best, color="tab:blue", alpha=0.15,
                    label="best to worst")
    ax.plot(generation, best, "-", color="tab:green", lw=1.8, label="best")
    ax.plot(generation, mean, "-", color="tab:blue", lw=1.2, label="mean")
    ax.plot(generation, worst, "-", color="tab:red", lw=1.0, label="worst")
    ax.set_xlabel("generation [-]")
    ax.set_ylabel(f"fitness [{args.fitness_unit}]")
    ax.set_title("GA fitness evolution (lower is better; a fall adds 100)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    add_evaluations_axis(ax, log, generation)
    return fig


def plot_ga_speed(log):
    generation = log.numbers("generation")
    best, median, fell = (log.numbers(c, empty_is_nan=True) for c in GA_SPEED_COLUMNS[1:])
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True,
                                      gridspec_kw={"height_ratios": [2, 1]})
    top.plot(generation, best, ".-", color="tab:green", lw=1.8, ms=4,
             label=f"best candidate (last: {best[-1]:.3f} m/s)")
    top.plot(generation, median, ".-", color="tab:blue", lw=1.2, ms=4,
             label=f"median candidate (last: {median[-1]:.3f} m/s)")
    top.set_ylabel("forward speed [m/s]")
    top.set_title("GA: forward speed per generation")
    top.legend(loc="best")
    bottom.bar(generation, [100.0 * f for f in fell], width=1.0, color="tab:red", alpha=0.6)
    bottom.set_ylim(0.0, 100.0)
    bottom.set_ylabel("walks that fell [%]")
    bottom.set_xlabel("generation [-]")
    for ax in (top, bottom):
        ax.grid(True, alpha=0.3)
    add_evaluations_axis(top, log, generation)
    return fig


def plot_ga(args):
    log = Log(args.csv)
    fitness = args.fitness
    if not fitness and not log.has(*GA_SPEED_COLUMNS):
        missing = [c for c in GA_SPEED_COLUMNS if not log.has(c)]
        print(f"plot.py: note: {args.csv} has no column{'s' if len(missing) > 1 else ''} "
              f"{', '.join(missing)} (a history from before naowalk optimize wrote them); "
              f"drawing the fitness as with --fitness", file=sys.stderr)
        fitness = True
    save(plot_ga_fitness(args, log) if fitness else plot_ga_speed(log), args.out)


def plot_speed_map(args):
    """Polar plot of the fastest validated walk per direction, and the turn in place as text."""
    log = Log(args.csv)
    log.require("direction", "direction_deg", "mean_progress_rate", "min_progress_rate", "falls")
    names = log.strings("direction")
    degrees = log.strings("direction_deg")
    mean = log.numbers("mean_progress_rate")
    low = log.numbers("min_progress_rate")
    falls = log.numbers("falls")
    walks = [(float(d), m, l, f, n) for d, m, l, f, n in zip(degrees, mean, low, falls, names) if d != "turn"]
    turns = [(n, m, f) for d, m, f, n in zip(degrees, mean, falls, names) if d == "turn"]
    if not walks:
        raise PlotError(f"{args.csv}: expected rows with a numeric direction_deg, got none")
    walks.sort()
    angles = [math.radians(w[0]) for w in walks] + [math.radians(walks[0][0]) + 2 * math.pi]
    means = [w[1] for w in walks] + [walks[0][1]]
    lows = [w[2] for w in walks] + [walks[0][2]]
    fig = plt.figure(figsize=(6, 6))
    ax = fig.add_subplot(projection="polar")
    ax.plot(angles, means, "o-", color="tab:blue", label="mean over fresh seeds")
    ax.plot(angles, lows, "--", color="tab:gray", label="slowest seed")
    for a, m, (_, _, _, f, _) in zip(angles, means, walks):
        if f > 0:
            ax.annotate(f"{int(f)} falls", (a, m), color="tab:red", fontsize=8)
    ax.set_theta_zero_location("N")  # forward (+x) up, left (+y) to the left
    ax.set_title("Fastest stable walk per direction (m/s)")
    text = "; ".join(f"{n.replace('turn_', '').replace('_', ' ')}: {m:.2f} rad/s" + (f" ({int(f)} falls)" if f else "")
                     for n, m, f in turns)
    if text:
        fig.text(0.5, 0.02, "Turn in place: " + text, ha="center", fontsize=9)
    ax.legend(loc="lower right", bbox_to_anchor=(1.1, -0.05), fontsize=8)
    save(fig, args.out)


def plot_tune(args):
    """A naowalk tune run: each pick candidate's selection speed and the best without a fall so far,
    against walks and against wall time, and the validated figure of the chosen set."""
    import json
    curve = os.path.join(args.dir, "curve.csv")
    log = Log(curve)
    log.require("generation", "walks", "wall_s", "selection_mean_progress_rate", "selection_falls",
                "best_selected_progress_rate")
    walks = log.numbers("walks")
    wall = log.numbers("wall_s", empty_is_nan=True)  # empty: a generation of an older session
    mean = log.numbers("selection_mean_progress_rate")
    falls = log.numbers("selection_falls")
    best = log.numbers("best_selected_progress_rate", empty_is_nan=True)  # empty: no candidate without a fall yet
    report_path = os.path.join(args.dir, "report.json")
    try:
        with open(report_path) as f:
            report = json.load(f)
    except (OSError, ValueError) as e:
        raise PlotError(f"{report_path}: expected a naowalk tune report, got {e}")
    unit = report.get("progress_rate_unit", "m/s")
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, x, label, total in ((axes[0], walks, "walks [-]", report.get("walks")),
                                (axes[1], wall, "wall time [s]", report.get("wall_time_s"))):
        ok = [(a, m) for a, m, f in zip(x, mean, falls) if f == 0]
        bad = [(a, m) for a, m, f in zip(x, mean, falls) if f > 0]
        if ok:
            ax.plot(*zip(*ok), "o", color="tab:blue", ms=5, label="pick candidate, no fall")
        if bad:
            ax.plot(*zip(*bad), "x", color="tab:red", ms=6, label="pick candidate that fell")
        steps = [(a, b) for a, b in zip(x, best) if b == b]  # NaN: nothing without a fall yet
        if steps:
            ax.step(*zip(*steps), where="post", color="tab:green", lw=1.8, label="best selected so far")
        if total is not None and "validated_mean_progress_rate" in report:
            ax.plot([total], [report["validated_mean_progress_rate"]], "*", color="black", ms=12,
                    label="validated: mean %.3f %s, %d/%d falls" % (report["validated_mean_progress_rate"], unit,
                                                                     report["validation_falls"],
                                                                     report["validation_seeds"]))
        ax.set_xlabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel(f"speed along the objective [{unit}]")
    axes[0].legend(loc="lower right", fontsize=8)
    fig.suptitle("naowalk tune %s (robot type %s)" % (report.get("scenario", "?"), report.get("robot_type", "?")))
    save(fig, args.out or os.path.join(args.dir, "curve.png"))


class Parser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        self.exit(2, f"{self.prog}: error: {message}\n")


def main(argv=None):
    parser = Parser(prog="plot.py", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)

    lqg = sub.add_parser("lqg", help="state estimator or controller-in-noise figure")
    lqg.add_argument("--csv", required=True, help="CSV log")
    lqg.add_argument("--out", required=True, help="output PNG")
    lqg.add_argument("--state-unit", default="m", help="unit of the state/output (default m)")
    lqg.add_argument("--control-unit", default="m/s^3",
                     help="unit of the control (default m/s^3, LIPM jerk input)")
    lqg.set_defaults(func=plot_lqg)

    walk = sub.add_parser("walk", help="top view, COM/ZMP time series, joint tracking")
    walk.add_argument("--csv", required=True, help="walk log CSV")
    walk.add_argument("--out-prefix", required=True, help="writes PREFIX_topview.png, ...")
    walk.add_argument("--joint", help="joint name, e.g. LKneePitch: also writes PREFIX_joint.png")
    walk.set_defaults(func=plot_walk)

    ga = sub.add_parser("ga", help="speed and falls per generation of a GA history")
    ga.add_argument("--csv", required=True, help="history.csv of naowalk optimize")
    ga.add_argument("--out", required=True, help="output PNG")
    ga.add_argument("--fitness", action="store_true",
                    help="draw the raw fitness (best, mean, worst, with the fall penalty)")
    ga.add_argument("--fitness-unit", default="-", help="unit of the fitness (default -)")
    ga.set_defaults(func=plot_ga)

    speed_map = sub.add_parser("speed-map", help="polar plot of tools/scripts/speed_map.sh's out/speed_map.csv")
    speed_map.add_argument("csv", help="out/speed_map.csv")
    speed_map.add_argument("out", help="output PNG")
    speed_map.set_defaults(func=plot_speed_map)

    tune = sub.add_parser("tune", help="speed against walks and wall time of a naowalk tune run")
    tune.add_argument("dir", help="the run's directory (curve.csv, report.json)")
    tune.add_argument("--out", help="output PNG (default DIR/curve.png)")
    tune.set_defaults(func=plot_tune)

    args = parser.parse_args(argv)
    try:
        args.func(args)
    except PlotError as e:
        print(f"plot.py: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
