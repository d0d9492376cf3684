#!/usr/bin/python3
"""Learns a run: from the stand pose, as far forward as possible in 10 s (task "run").

    /usr/bin/python3 tools/python/examples/train_run.py --out out/run [--generations 2000] [--resume]
        [--seed 1] [--threads 2] [--population 24] [--episodes 2] [--seconds 10] [--evaluate N]

The policy (tools/loop/run_task.h) moves the 18 arm and leg joints (all but the head and the
hip yaw-pitch): target = base + ramp(t) * action_scale_rad * clamp(action, -1, 1), on a clock of
period stride_period_s. It is linear in the observation and mirror-symmetric (the right side
does what the left did half a stride earlier, mirrored: MIRROR_SIGN). Two gaits:
  --gait primitive (default): the base is the task's step primitive (primitive = 1), whose
    settings are 11 genes (PRIMITIVE_GENES); the layer adds a feedback of the torso's roll and
    pitch rates to the hips and ankles (FEEDBACK) and a posture bias per leg joint (POSTURE):
    20 genes. The soles stay apart (--foot-width-min, FOOT_WIDTH_MIN_M: the real server's
    self-collision rule).
  --gait harmonics: the base is the stand pose; the layer carries per joint a bias and the clock's
    first two harmonics, and the feedback (49 genes), and two genes set the stride's period and
    the servo's gain (TIMING_GENES): 51 genes.

The search is CMA-ES (Hansen's (mu/mu_w, lambda) with rank-one and rank-mu updates, written here
from the published algorithm; --start-from restarts it around another run's best), maximising
per candidate the mean over --episodes episodes of
  distance_x_m - 0.5 |deviation_y_m| + 0.3 * (time survived, s) - (1 if it fell),
each episode played in C++ (naowalk.run_scenario with the candidate's policy file, the player
that naowalk walk and naowalk agent run) with configs/noise_ga.yaml's noise on seeds that the
generation fixes (common random numbers: every candidate of a generation meets the same seeds).
Every --validate-every generations the search's mean is played on 8 fixed validation seeds
(200001-200008, none of the README's report seeds 1001-1050); the best mean so far is
OUT/policy.yaml.

Deterministic: each episode depends only on its policy and seed, the results are gathered in
order, so the same --seed gives the same run for any --threads; OUT/checkpoint.json is written
atomically after every generation and --resume continues it exactly. OUT/curve.csv (one row per
generation: episodes and simulated steps so far, the population's distances and falls, the
validated mean) is deterministic; OUT/wall_times.csv has the wall clock; OUT/curve.png both.
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import sys
import time

import numpy as np

import naowalk
from naowalk.policy import write_task_policy

CONTROL_PERIOD_S = 0.02
VALIDATION_SEEDS = tuple(range(200001, 200009))
# The left side's joints the genes move; the right side mirrors them. Pitch axes (y) are the same
# on both sides; roll and yaw axes (x, z) change sign in the mirror.
LEFT_JOINTS = ("LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll", "LShoulderPitch",
               "LShoulderRoll", "LElbowYaw", "LElbowRoll")
MIRROR_SIGN = {"HipRoll": -1, "HipPitch": 1, "KneePitch": 1, "AnklePitch": 1, "AnkleRoll": -1, "ShoulderPitch": 1,
               "ShoulderRoll": -1, "ElbowYaw": -1, "ElbowRoll": -1}
CLOCK = ("clock:sin_phase", "clock:cos_phase", "clock:sin_2phase", "clock:cos_2phase")
# Feedback genes: (observation, left joint). Roll rate to the roll joints, pitch rate to the pitch
# joints; mirrored, the roll rate and the roll joint both change sign, so the gain is the same.
FEEDBACK = (("gyro_T_radps:x", "LHipRoll"), ("gyro_T_radps:x", "LAnkleRoll"), ("gyro_T_radps:y", "LHipPitch"),
            ("gyro_T_radps:y", "LAnklePitch"))
FEEDBACK_SCALE = 0.05  # rad per rad/s per unit gene: the genes stay of one size
# Two genes set the task's clock and servo around the given settings: stride_period_s times
# exp(0.2 g) within [0.2, 0.6] s, servo_kp_per_s times exp(0.3 g) within [20, 99] /s.
TIMING_GENES = (("stride_period_s", 0.2, 0.2, 0.6), ("servo_kp_per_s", 0.3, 20.0, 99.0))
GENES = len(LEFT_JOINTS) * 5 + len(FEEDBACK) + len(TIMING_GENES)


# The real server freezes a leg's joints for 1 s when two of the robot's boxes overlap by more
# than 4 cm while it plays (rcssserver3d's self-collision rule, not in naowalk's world): feet
# closer than hip width less 1 cm each side can trip it, so the search keeps them apart.
FOOT_WIDTH_MIN_M = -0.01  # --foot-width-min
# --gait primitive: the step primitive's settings (run_task.h) as genes, each value = start +
# scale * gene within [low, high] (servo_kp_per_s: start * exp(scale * gene)), then the linear
# layer's feedback (FEEDBACK) and a bias per left leg joint (POSTURE, mirrored on the right).
PRIMITIVE_GENES = (("stride_period_s", 0.32, 0.04, 0.16, 0.6), ("duty", 0.5, 0.05, 0.25, 0.75),
                   ("step_length_m", 0.08, 0.02, 0.0, 0.3), ("lift_m", 0.03, 0.01, 0.0, 0.12),
                   ("stance_height_m", 0.21, 0.01, 0.13, 0.265), ("push_m", 0.005, 0.005, 0.0, 0.06),
                   ("foot_x_m", 0.0, 0.01, -0.1, 0.1), ("foot_width_m", 0.0, 0.01, FOOT_WIDTH_MIN_M, 0.08),
                   ("lean_rad", 0.1, 0.05, -0.3, 0.6), ("arm_swing_rad", 0.2, 0.1, -1.0, 1.0),
                   ("servo_kp_per_s", 40.0, 0.3, 5.0, 99.0))
POSTURE = ("LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll")
POSTURE_SCALE = 0.05  # rad per unit gene
PRIMITIVE_GENE_COUNT = len(PRIMITIVE_GENES) + len(FEEDBACK) + len(POSTURE)


def gene_count(gait):
    return PRIMITIVE_GENE_COUNT if gait == "primitive" else GENES


def settings_of(genes, settings, gait="harmonics", foot_width_min_m=FOOT_WIDTH_MIN_M):
    """The task settings a candidate plays with: the given ones, its timing or primitive genes
    applied."""
    out = dict(settings)
    if gait == "primitive":
        out["primitive"] = 1.0
        for k, (name, start, scale, low, high) in enumerate(PRIMITIVE_GENES):
            if name == "foot_width_m":
                low = foot_width_min_m
            value = start * math.exp(scale * genes[k]) if name == "servo_kp_per_s" else start + scale * genes[k]
            out[name] = float(np.clip(value, low, high))
        return out
    base = GENES - len(TIMING_GENES)
    for k, (name, scale, low, high) in enumerate(TIMING_GENES):
        out[name] = float(np.clip(settings[name] * math.exp(scale * genes[base + k]), low, high))
    return out


def initial_genes():
    """A stepping gait to start from: the thigh swings +-0.25 rad, the knee lifts in the swing
    half, the ankle keeps the sole level, the arms swing against the legs (rad)."""
    g = np.zeros(GENES)

    def put(joint, bias=0.0, s1=0.0, c1=0.0, s2=0.0, c2=0.0):
        k = LEFT_JOINTS.index(joint) * 5
        g[k:k + 5] = (bias, s1, c1, s2, c2)

    put("LHipPitch", c1=0.25)
    put("LKneePitch", bias=0.1, s1=0.15, c2=-0.07)
    put("LAnklePitch", bias=-0.1, s1=-0.15, c1=-0.25, c2=0.07)
    put("LShoulderPitch", c1=-0.3)
    return g


class Layout:
    """Where the genes go in the policy's one linear layer (action x observation)."""

    def __init__(self, observation_names, action_names):
        self.obs = {name: i for i, name in enumerate(observation_names)}
        self.act = {name: i for i, name in enumerate(action_names)}
        self.shape = (len(action_names), len(observation_names))
        for joint in LEFT_JOINTS:
            if joint not in self.act or "R" + joint[1:] not in self.act:
                raise ValueError("train_run: expected the action to move %s and its mirror, got %s"
                                 % (joint, ", ".join(action_names)))

    def weights(self, genes, gait="harmonics"):
        if gait == "primitive":
            return self.primitive_weights(genes)
        w = np.zeros(self.shape)
        b = np.zeros(self.shape[0])
        for j, joint in enumerate(LEFT_JOINTS):
            bias, s1, c1, s2, c2 = genes[5 * j:5 * j + 5]
            sign = MIRROR_SIGN[joint[1:]]
            left, right = self.act[joint], self.act["R" + joint[1:]]
            # Half a stride later: the first harmonic changes sign, the second does not.
            for row, m, h1 in ((left, 1.0, 1.0), (right, sign, -1.0)):
                b[row] = m * bias
                w[row, self.obs[CLOCK[0]]] = m * h1 * s1
                w[row, self.obs[CLOCK[1]]] = m * h1 * c1
                w[row, self.obs[CLOCK[2]]] = m * s2
                w[row, self.obs[CLOCK[3]]] = m * c2
        base = 5 * len(LEFT_JOINTS)
        for k, (feature, joint) in enumerate(FEEDBACK):
            gain = FEEDBACK_SCALE * genes[base + k]
            w[self.act[joint], self.obs[feature]] = gain
            w[self.act["R" + joint[1:]], self.obs[feature]] = gain
        return w, b


    def primitive_weights(self, genes):
        """On the step primitive: the feedback and a mirrored bias per leg joint."""
        w = np.zeros(self.shape)
        b = np.zeros(self.shape[0])
        base = len(PRIMITIVE_GENES)
        for k, (feature, joint) in enumerate(FEEDBACK):
            gain = FEEDBACK_SCALE * genes[base + k]
            w[self.act[joint], self.obs[feature]] = gain
            w[self.act["R" + joint[1:]], self.obs[feature]] = gain
        base += len(FEEDBACK)
        for k, joint in enumerate(POSTURE):
            bias = POSTURE_SCALE * genes[base + k]
            b[self.act[joint]] = bias
            b[self.act["R" + joint[1:]]] = MIRROR_SIGN[joint[1:]] * bias
        return w, b


class Cmaes:
    """CMA-ES, maximising; its whole state is plain numbers (the checkpoint)."""

    def __init__(self, mean, sigma, population, seed):
        n = len(mean)
        self.n, self.lam = n, population
        self.mu = population // 2
        w = np.log(self.mu + 0.5) - np.log(np.arange(1, self.mu + 1))
        self.w = w / w.sum()
        self.mueff = 1.0 / np.sum(self.w ** 2)
        self.cc = (4 + self.mueff / n) / (n + 4 + 2 * self.mueff / n)
        self.cs = (self.mueff + 2) / (n + self.mueff + 5)
        self.c1 = 2 / ((n + 1.3) ** 2 + self.mueff)
        self.cmu = min(1 - self.c1, 2 * (self.mueff - 2 + 1 / self.mueff) / ((n + 2) ** 2 + self.mueff))
        self.damps = 1 + 2 * max(0.0, math.sqrt((self.mueff - 1) / (n + 1)) - 1) + self.cs
        self.chin = math.sqrt(n) * (1 - 1 / (4 * n) + 1 / (21 * n * n))
        self.mean = np.array(mean, dtype=float)
        self.sigma = float(sigma)
        self.C = np.eye(n)
        self.pc = np.zeros(n)
        self.ps = np.zeros(n)
        self.generation = 0
        self.rng = np.random.Generator(np.random.PCG64(seed))

    def ask(self):
        values, vectors = np.linalg.eigh(self.C)
        self._B, self._D = vectors, np.sqrt(np.maximum(values, 1e-20))
        self._z = self.rng.standard_normal((self.lam, self.n))
        self._y = self._z @ np.diag(self._D) @ self._B.T
        return self.mean + self.sigma * self._y

    def tell(self, fitness):
        order = np.argsort(-np.asarray(fitness), kind="stable")[:self.mu]
        y = self._y[order]
        yw = self.w @ y
        self.mean = self.mean + self.sigma * yw
        inv_sqrt_c = self._B @ np.diag(1 / self._D) @ self._B.T
        self.ps = (1 - self.cs) * self.ps + math.sqrt(self.cs * (2 - self.cs) * self.mueff) * (inv_sqrt_c @ yw)
        self.generation += 1
        hsig = (np.linalg.norm(self.ps) / math.sqrt(1 - (1 - self.cs) ** (2 * self.generation)) / self.chin
                < 1.4 + 2 / (self.n + 1))
        self.pc = (1 - self.cc) * self.pc + hsig * math.sqrt(self.cc * (2 - self.cc) * self.mueff) * yw
        rank_mu = (y.T * self.w) @ y
        self.C = ((1 - self.c1 - self.cmu) * self.C + self.c1 * (np.outer(self.pc, self.pc)
                  + (1 - hsig) * self.cc * (2 - self.cc) * self.C) + self.cmu * rank_mu)
        self.C = (self.C + self.C.T) / 2
        self.sigma *= math.exp((self.cs / self.damps) * (np.linalg.norm(self.ps) / self.chin - 1))

    def state(self):
        return {"mean": self.mean.tolist(), "sigma": self.sigma, "C": self.C.tolist(), "pc": self.pc.tolist(),
                "ps": self.ps.tolist(), "generation": self.generation, "rng": self.rng.bit_generator.state}

    def restore(self, s):
        self.mean, self.sigma, self.C = np.array(s["mean"]), s["sigma"], np.array(s["C"])
        self.pc, self.ps, self.generation = np.array(s["pc"]), np.array(s["ps"]), s["generation"]
        self.rng.bit_generator.state = s["rng"]


def fitness_of(summary, seconds):
    survived = summary["fall_time_s"] if summary["fell"] else seconds
    return (summary["distance_x_m"] - 0.5 * abs(summary["deviation_y_m"]) + 0.3 * survived
            - (1.0 if summary["fell"] else 0.0))


def write_policy(path, layout, genes, settings, header, gait="harmonics", foot_width_min_m=FOOT_WIDTH_MIN_M):
    w, b = layout.weights(genes, gait)
    n = layout.shape[1]
    write_task_policy(path, "run", settings_of(genes, settings, gait, foot_width_min_m), [(w, b, "none")],
                      np.zeros(n), np.ones(n), header=header)


class Player:
    """naowalk.run_scenario("run", policy=..., noise=..., seed=...) with the model, world and
    scenario loaded once: each job is one episode of the C++ player, GIL released."""

    def __init__(self, args):
        scenario = naowalk.load_scenario("run")
        self.params = naowalk.load_walk_params(scenario.params_path(os.path.join(naowalk.data_dir(), "configs")))
        self.model = naowalk.load_robot(args.robot)
        self.world, self.scenario = naowalk._apply_noise(args.noise, naowalk.load_world_config(None, None), scenario)
        self.seconds = args.seconds

    def __call__(self, job):
        path, seed = job
        return naowalk._core.run_scenario(self.model, self.world, self.scenario, self.params, None, int(seed),
                                          self.seconds, path)


def play_all(pool, jobs, player):
    """Summaries of (policy path, seed) jobs, in order."""
    return list(pool.map(player, jobs))


def plot(out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = list(csv.DictReader(open(os.path.join(out, "curve.csv"))))
    walls = {int(r["generation"]): float(r["wall_s"]) for r in csv.DictReader(open(os.path.join(out, "wall_times.csv")))}
    steps = np.array([float(r["steps"]) for r in rows]) / 1e6
    wall = np.array([walls.get(int(r["generation"]), np.nan) for r in rows]) / 3600
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, x, label in ((axes[0], steps, "simulated steps (millions)"), (axes[1], wall, "wall time on 2 cores (h)")):
        ax.plot(x, [float(r["mean_distance_m"]) for r in rows], label="population mean distance (m)", lw=0.8)
        ax.plot(x, [float(r["best_distance_m"]) for r in rows], label="best candidate's distance (m)", lw=0.8)
        validated = [(xi, float(r["validated_distance_m"])) for xi, r in zip(x, rows) if r["validated_distance_m"]]
        if validated:
            ax.plot(*zip(*validated), "k.-", label="search mean, 8 validation seeds (m)")
        ax2 = ax.twinx()
        ax2.plot(x, [float(r["fell_fraction"]) for r in rows], color="tab:red", lw=0.5, alpha=0.6)
        ax2.set_ylabel("share of episodes that fell", color="tab:red")
        ax2.set_ylim(0, 1)
        ax.set_xlabel(label)
        ax.set_ylabel("distance in the episode (m)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper left", fontsize=8)
    fig.suptitle("train_run.py: CMA-ES on the run task (configs/noise_ga.yaml noise)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "curve.png"), dpi=100)
    plt.close(fig)


def evaluate(policy, seeds, threads, robot):
    """The policy on the README's report seeds 1001-(1000+seeds), GA noise, 10 s: naowalk walk's figures."""
    with concurrent.futures.ThreadPoolExecutor(threads) as pool:
        runs = list(pool.map(lambda s: naowalk.run_scenario("run", policy=policy, noise="noise_ga.yaml", seed=s,
                                                            robot=robot), range(1001, 1001 + seeds)))
    d = [r["distance_x_m"] for r in runs]
    return {"policy": policy, "seeds": [1001, 1000 + seeds], "distance_x_m": d, "mean_distance_x_m": float(np.mean(d)),
            "min_distance_x_m": float(np.min(d)), "falls": int(sum(r["fell"] for r in runs))}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--generations", type=int, default=2000)
    ap.add_argument("--population", type=int, default=24)
    ap.add_argument("--episodes", type=int, default=2, help="episodes (seeds) per candidate")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--sigma", type=float, default=None,
                    help="CMA-ES's initial step, in gene units (default 0.5 for primitive, 0.1 rad for harmonics)")
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--noise", default="noise_ga.yaml")
    ap.add_argument("--robot", type=int, default=0)
    ap.add_argument("--validate-every", type=int, default=10)
    ap.add_argument("--gait", choices=("primitive", "harmonics"), default="primitive",
                    help="primitive: genes set the step primitive (PRIMITIVE_GENES); harmonics: the clock's "
                         "harmonics per joint on the stand pose (GENES)")
    ap.add_argument("--foot-width-min", type=float, default=FOOT_WIDTH_MIN_M,
                    help="--gait primitive: the least foot_width_m the search may set (m; default %g: the real "
                         "server's self-collision rule, see FOOT_WIDTH_MIN_M)" % FOOT_WIDTH_MIN_M)
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--start-from", metavar="CHECKPOINT",
                    help="start the search's mean at the best validated genes of another run's checkpoint.json "
                         "(a restart with a new step size and population around a run that converged)")
    ap.add_argument("--evaluate", type=int, default=0, metavar="N",
                    help="only play OUT/policy.yaml on seeds 1001..1000+N and print the table")
    for row in naowalk.env.RUN_SETTINGS.values():
        ap.add_argument("--" + row["name"].replace("_", "-"), type=float, default=None,
                        help="%s (%s; default %g)" % (row["meaning"], row["unit"], row["default"]))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    policy_path = os.path.join(args.out, "policy.yaml")
    if args.evaluate:
        print(json.dumps(evaluate(policy_path, args.evaluate, args.threads, args.robot), indent=1))
        return
    defaults = {"stride_period_s": 0.32, "ramp_s": 0.5, "action_scale_rad": 1.0, "action_smoothing": 0.0,
                "servo_kp_per_s": 60.0}
    settings = {k: (getattr(args, k) if getattr(args, k) is not None else defaults[k]) for k in defaults}
    env = naowalk.Env("run", robot=args.robot, **settings)
    layout = Layout(env.observation_names, env.action_names)
    checkpoint = os.path.join(args.out, "checkpoint.json")
    start_genes = initial_genes() if args.gait == "harmonics" else np.zeros(PRIMITIVE_GENE_COUNT)
    if args.start_from:
        try:
            start_genes = np.array(json.load(open(args.start_from))["best"]["genes"], dtype=float)
        except (OSError, ValueError, KeyError, TypeError) as e:
            sys.exit("train_run.py: --start-from: expected a train_run.py checkpoint.json with best genes, got %s (%s)"
                     % (args.start_from, e))
        if len(start_genes) != gene_count(args.gait):
            sys.exit("train_run.py: --start-from: expected %d genes for --gait %s, got %d in %s"
                     % (gene_count(args.gait), args.gait, len(start_genes), args.start_from))
    sigma = args.sigma if args.sigma is not None else (0.5 if args.gait == "primitive" else 0.1)
    es = Cmaes(start_genes, sigma, args.population, args.seed)
    best = {"validated_distance_m": -1e9, "generation": -1, "genes": None}
    totals = {"episodes": 0, "steps": 0, "wall_s": 0.0}
    if args.resume:
        if not os.path.exists(checkpoint):
            sys.exit("train_run.py: --resume: expected %s, got no such file" % checkpoint)
        state = json.load(open(checkpoint))
        if state["settings"] != settings or state["args"] != [args.population, args.episodes, args.seed,
                                                               args.seconds, args.noise, args.robot, args.gait,
                                                               args.foot_width_min]:
            sys.exit("train_run.py: --resume: expected the checkpoint's settings %s, got %s"
                     % (state["settings"], settings))
        es.restore(state["cmaes"])
        best, totals = state["best"], state["totals"]
        with open(os.path.join(args.out, "curve.csv")) as f:  # rows past the checkpoint (a kill) go
            rows = [r for r in csv.reader(f)][: es.generation + 1]
        with open(os.path.join(args.out, "curve.csv"), "w", newline="") as f:
            csv.writer(f, lineterminator="\n").writerows(rows)
        with open(os.path.join(args.out, "wall_times.csv")) as f:
            walls = [r for r in csv.reader(f)][: es.generation + 1]
        with open(os.path.join(args.out, "wall_times.csv"), "w", newline="") as f:
            csv.writer(f, lineterminator="\n").writerows(walls)
    else:
        with open(os.path.join(args.out, "curve.csv"), "w") as f:
            f.write("generation,episodes,steps,mean_fitness,best_fitness,mean_distance_m,best_distance_m,"
                    "fell_fraction,sigma,validated_distance_m,validated_falls\n")
        with open(os.path.join(args.out, "wall_times.csv"), "w") as f:
            f.write("generation,wall_s\n")
    player = Player(args)
    scratch = os.path.join(args.out, "candidates")
    os.makedirs(scratch, exist_ok=True)
    header = ("train_run.py --gait %s --seed %d --population %d --episodes %d --seconds %g --noise %s%s; settings %s"
              % (args.gait, args.seed, args.population, args.episodes, args.seconds, args.noise,
                 " --foot-width-min %g%s" % (args.foot_width_min, " --start-from a checkpoint whose best genes are %s"
                                             % [float("%.6g" % g) for g in start_genes] if args.start_from else ""),
                 settings))
    with concurrent.futures.ThreadPoolExecutor(args.threads) as pool:
        while es.generation < args.generations:
            start = time.time()
            g = es.generation
            candidates = es.ask()
            seeds = np.random.Generator(np.random.PCG64([args.seed, g])).integers(10 ** 5, 10 ** 9, args.episodes)
            paths = [os.path.join(scratch, "c%02d.yaml" % i) for i in range(len(candidates))]
            for path, genes in zip(paths, candidates):
                write_policy(path, layout, genes, settings, header, args.gait, args.foot_width_min)
            runs = play_all(pool, [(p, s) for p in paths for s in seeds], player)
            fit = np.array([fitness_of(r, args.seconds) for r in runs]).reshape(len(candidates), args.episodes)
            dist = np.array([r["distance_x_m"] for r in runs]).reshape(len(candidates), args.episodes)
            fitness = fit.mean(axis=1)
            es.tell(fitness)
            totals["episodes"] += len(runs)
            totals["steps"] += int(sum(round(r["sim_time_s"] / CONTROL_PERIOD_S) for r in runs))
            validated = ""
            validated_falls = ""
            if es.generation % args.validate_every == 0 or es.generation == args.generations:
                mean_path = os.path.join(scratch, "mean.yaml")
                write_policy(mean_path, layout, es.mean, settings, header, args.gait, args.foot_width_min)
                checks = play_all(pool, [(mean_path, s) for s in VALIDATION_SEEDS], player)
                totals["episodes"] += len(checks)
                totals["steps"] += int(sum(round(r["sim_time_s"] / CONTROL_PERIOD_S) for r in checks))
                score = float(np.mean([r["distance_x_m"] for r in checks]))
                falls = int(sum(r["fell"] for r in checks))
                validated, validated_falls = "%.4f" % score, str(falls)
                # The best no-fall mean (a fall counts as losing its seed's distance).
                value = score - 100.0 * falls
                if value > best["validated_distance_m"]:
                    best = {"validated_distance_m": value, "generation": es.generation, "genes": es.mean.tolist(),
                            "falls": falls, "distance_m": score}
                    write_policy(policy_path, layout, es.mean, settings,
                                 header + "\ngeneration %d: %.3f m mean on validation seeds %d-%d, %d falls"
                                 % (es.generation, score, VALIDATION_SEEDS[0], VALIDATION_SEEDS[-1], falls), args.gait,
                                 args.foot_width_min)
            totals["wall_s"] += time.time() - start
            with open(os.path.join(args.out, "curve.csv"), "a") as f:
                f.write("%d,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.6g,%s,%s\n" % (
                    es.generation, totals["episodes"], totals["steps"], fitness.mean(), fitness.max(), dist.mean(),
                    dist.mean(axis=1).max(), np.mean([r["fell"] for r in runs]), es.sigma, validated,
                    validated_falls))
            with open(os.path.join(args.out, "wall_times.csv"), "a") as f:
                f.write("%d,%.2f\n" % (es.generation, totals["wall_s"]))
            state = {"cmaes": es.state(), "best": best, "totals": totals, "settings": settings,
                     "args": [args.population, args.episodes, args.seed, args.seconds, args.noise, args.robot,
                              args.gait, args.foot_width_min]}
            with open(checkpoint + ".tmp", "w") as f:
                json.dump(state, f)
            os.replace(checkpoint + ".tmp", checkpoint)
            if es.generation % 10 == 0 or es.generation == args.generations:
                print("train_run: generation %d, %d episodes, %.1f M steps, %.0f s: population %.2f m (best %.2f), "
                      "fell %.0f%%, sigma %.3g%s" % (
                          es.generation, totals["episodes"], totals["steps"] / 1e6, totals["wall_s"], dist.mean(),
                          dist.mean(axis=1).max(), 100 * np.mean([r["fell"] for r in runs]), es.sigma,
                          (", validated %s m, %s falls" % (validated, validated_falls)) if validated else ""),
                      flush=True)
                plot(args.out)
    plot(args.out)


if __name__ == "__main__":
    main()
