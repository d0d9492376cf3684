#!/usr/bin/python3
"""Every shipped walk parameter set in naowalk's world and on a running rcssserver3d, side by side.

    tools/scripts/side_by_side.py [--restart CMD] [--host H] [--port P] [--monitor-port M] [--out DIR]

For each set it runs `naowalk walk` and `naowalk agent` (with the trainer) on the set's scenario
and prints one Markdown row: progress along the scenario's objective, sideways (off course),
heading change and fall, in both, and the progress difference. --restart runs CMD (through the
shell) before each agent run, so that each walk meets a fresh server (a sync-mode server without
beam noise then repeats a walk to the last digit). Each run's JSON goes to DIR (default
side_by_side/). The server is yours to start: see docs/agent.md for its settings.
"""
import argparse
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# (scenario, parameter file): every walk_*.yaml in configs/ on the scenario it was made for (the
# robot type is the file's).
SETS = [
    ("forward", "walk_default.yaml"),
    ("forward", "walk_forward.yaml"),
    ("forward", "walk_forward_ga.yaml"),
    ("forward", "walk_forward_type1.yaml"),
    ("forward", "walk_forward_type2.yaml"),
    ("forward", "walk_forward_type3.yaml"),
    ("forward", "walk_forward_type4.yaml"),
    ("omni", "walk_omni.yaml"),
    ("map-forward-left", "walk_map_forward_left.yaml"),
    ("map-forward-right", "walk_map_forward_right.yaml"),
    ("map-left", "walk_map_left.yaml"),
    ("map-right", "walk_map_right.yaml"),
    ("map-backward", "walk_map_backward.yaml"),
    ("map-back-left", "walk_map_back_left.yaml"),
    ("map-back-right", "walk_map_back_right.yaml"),
    ("map-turn-left", "walk_map_turn_left.yaml"),
]


def find_naowalk():
    if os.environ.get("NAOWALK"):
        return os.environ["NAOWALK"]
    for candidate in (os.path.join(ROOT, "build", "tools", "naowalk"), os.path.join(ROOT, "..", "..", "bin", "naowalk")):
        if os.access(candidate, os.X_OK):
            return candidate
    return "naowalk"


def run_json(command):
    done = subprocess.run(command, capture_output=True, text=True)
    try:
        return json.loads(done.stdout)
    except json.JSONDecodeError:
        sys.exit("side_by_side: %s: exit %d: %s" % (" ".join(command), done.returncode, done.stderr.strip()))


def cells(summary, turn):
    unit = "rad" if turn else "m"
    return ["%.2f %s" % (summary["progress"], unit), "%+.2f m" % summary["off_course_m"],
            "%+.1f°" % math.degrees(summary["heading_change_rad"]), "yes" if summary["fell"] else "no"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--restart", help="shell command that starts a fresh server before each agent run")
    parser.add_argument("--host", default="127.0.0.1")
    parser.add_argument("--port", type=int, default=3100)
    parser.add_argument("--monitor-port", type=int, default=3200)
    parser.add_argument("--out", default="side_by_side")
    args = parser.parse_args()
    naowalk = find_naowalk()
    os.makedirs(args.out, exist_ok=True)
    print("| Set | Scenario | naowalk progress | sideways | heading | fell | server progress | sideways | heading "
          "| fell | progress difference |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for scenario, params in SETS:
        world = run_json([naowalk, "walk", "--scenario", scenario, "--params", params, "--quiet", "--json", "-"])
        if args.restart:
            subprocess.run(args.restart, shell=True, check=True)
        server = run_json([naowalk, "agent", "--scenario", scenario, "--params", params, "--host", args.host,
                           "--port", str(args.port), "--monitor-port", str(args.monitor_port), "--quiet",
                           "--json", "-"])
        stem = os.path.join(args.out, "%s_%s" % (scenario, params[:-5]))
        for name, summary in (("naowalk", world), ("server", server)):
            with open("%s_%s.json" % (stem, name), "w") as out:
                json.dump(summary, out, indent=1)
        if server["ground_truth"] != "server":
            print("side_by_side: %s: the server sent no pose; its columns are odometry" % scenario, file=sys.stderr)
        turn = scenario.endswith("turn-left") or scenario == "turn"
        difference = (server["progress"] - world["progress"]) / abs(world["progress"]) * 100.0
        status = "" if server["status"] in ("ok", "fell") else " (%s)" % server["status"]
        print("| `%s` | %s | %s | %s | %+.1f%%%s |" % (params, scenario, " | ".join(cells(world, turn)),
                                                     " | ".join(cells(server, turn)), difference, status))
        sys.stdout.flush()


if __name__ == "__main__":
    main()
