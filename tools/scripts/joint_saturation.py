#!/usr/bin/python3
"""How hard a logged walk drives its joints: the agent-side servo's velocities, rebuilt from the
log's joint targets and perceived angles with the servo law of tools/loop/servo_stage.h, the share of
ticks at SimSpark's joint-speed limit, and the tracking error.

usage: tools/scripts/joint_saturation.py RUN.csv [--kp 40] [--no-compensation] [--limit 6.1395] [--skip-s 1]
  RUN.csv is a `naowalk walk --log` file; prints one row per leg joint.
"""
import argparse
import csv
import math
import sys

LEG_JOINTS = ["HipYawPitch", "HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log")
    ap.add_argument("--kp", type=float, default=40.0, help="servo_kp_per_s of the run (1/s)")
    ap.add_argument("--no-compensation", action="store_true", help="the run had servo_latency_compensation false")
    ap.add_argument("--limit", type=float, default=6.1395, help="joint speed limit (rad/s)")
    ap.add_argument("--skip-s", type=float, default=1.0, help="leave out the start of the walk (s)")
    ap.add_argument("--step-s", type=float, default=0.02)
    a = ap.parse_args()
    try:
        with open(a.log, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"joint_saturation: {a.log}: expected a readable walk log, got {e.strerror}")
    if not rows or "q_target_LKneePitch" not in rows[0] or "q_LKneePitch" not in rows[0]:
        sys.exit(f"joint_saturation: {a.log}: expected a `naowalk walk --log` file with q_target_* and q_* columns")
    skip = int(round(a.skip_s / a.step_s))
    print(f"| Joint | Ticks at the speed limit | Max |v| (rad/s) | RMS target - angle (deg) |")
    print("|---|---|---|---|")
    for side in "LR":
        for name in LEG_JOINTS:
            joint = side + name
            if "q_target_" + joint not in rows[0]:
                continue
            target = [float(r["q_target_" + joint]) for r in rows]
            angle = [float(r["q_" + joint]) for r in rows]
            in_flight, saturated, counted, v_max, sq = 0.0, 0, 0, 0.0, 0.0
            for n in range(len(rows)):
                q = angle[n] + (0.0 if a.no_compensation else in_flight * a.step_s)
                v = max(-a.limit, min(a.limit, a.kp * (target[n] - q)))
                in_flight = v
                if n < skip:
                    continue
                counted += 1
                saturated += abs(v) >= a.limit - 1e-9
                v_max = max(v_max, abs(v))
                sq += (target[n] - angle[n]) ** 2
            if counted:
                print(f"| {joint} | {100.0 * saturated / counted:.1f}% | {v_max:.2f} | "
                      f"{math.degrees(math.sqrt(sq / counted)):.2f} |")


if __name__ == "__main__":
    main()
