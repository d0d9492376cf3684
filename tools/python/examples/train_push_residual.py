#!/usr/bin/python3
"""Trains a residual on the paper's walk engine that keeps it walking when pushed.

    /usr/bin/python3 tools/python/examples/train_push_residual.py [--iterations 600] [--out out/push_residual]
        [--resume] [--seed 0] [--threads 2] [--evaluate SEEDS] [--split-after N] [--push-scale MIN MAX]

Task push-residual (naowalk.Env, configs/noise_ga.yaml's noise): the engine walks forward with
configs/walk_forward.yaml and, in every 6 s episode, one push arrives at 2-4 s from within 45 deg
of the front, back, left or right (in turn), of 0.8-1.8 times the impulse the engine alone
survives from that side (SIDES). The residual acts only once the push shows (the gate: for
GATE_HOLD_S from each tick whose gyro roll or pitch rate exceeds GATE_*, which the walk alone
stays below), so the walk without a push is the engine's. The policy is linear in 14 features
of the normalised observation (the torso's rates and accelerations, the feet's contacts and
forces, the gait's clock, support foot and phase; FEATURES), mirror-symmetric (it meets a push
from the left as one from the right, mirrored), and adds its action times 0.2 rad to the
engine's targets of the 10 leg joints (naowalk.LEG_JOINTS). Reward per tick: forward velocity,
minus effort, minus 20 on a fall, minus the torso's squared tilt (x 2) and roll and pitch rate
(x 0.02), which tell a recovering step from a falling one at once.

Why the gate and the search: this walk falls under 0.02 rad of white noise on its leg targets,
and a residual that acts all the time changes every later step, so that a change of 0.0003 in
one weight flips whether a push 2-4 s later fells it. Without the gate, two PPO runs (16 and 32
environments, 349 and 456 iterations: 5 600 and 14 600 episodes of pushes of 1-5 N s) and four
runs of this search (150-450 iterations) left the share of episodes that fell where it started
(PPO: 69% in the first 100 iterations, 73% in the last 49; 66% and 68%). With the gate, every
candidate meets the push in the same state. Augmented random search (Mania, Guy and Recht, 2018,
"V2-t") perturbs the weights, each perturbation a whole feedback law, and plays the + and -
versions of every one on the same episodes (common random numbers): a push that fells both or
neither cancels, so only the pushes the policy decides count.

Each iteration: K = 8 directions in weight space, each played +-nu on the iteration's E = 8
episodes (their seeds fixed by --seed and the iteration), and the current policy on the same
episodes for the curve; the best b = 4 directions step the weights; the observation
normalisation then takes in every state played. Episodes run on --threads Python threads
(naowalk.Env releases the GIL), each episode's result depending only on its weights and seed: the
same --seed gives the same run for any thread count, a shorter run is a longer one cut at its
last iteration, and --resume continues OUT/checkpoint.npz (written atomically after every
iteration) exactly.

--split-after N (0: never) keeps the policy linear to iteration N and from then on weighs each
feature's positive and negative part apart (relu(x) and relu(-x)), so that it may answer a fall
forward otherwise than a fall backward; README, "Push recovery with a learned residual", has
what that gave.

OUT/ holds the learning curve (curve.csv, curve.png: the current policy's return, speed and
falls on each iteration's episodes), the policy as a plain file (policy.yaml, naowalk-policy-1:
naowalk walk / push / agent / tune --policy run it in C++; policy_<iteration>.yaml every 50
iterations), and with --evaluate the push-recovery table and the walking speed with and
without the policy on fresh seeds (result.json), measured by the CLI.
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import time

import numpy as np
import torch
from torch import nn

import naowalk
from naowalk.policy import write_policy

# The sides of naowalk push's table: the push's direction (deg, field frame) and the impulse the
# engine alone survives from there (README, Push recovery: seeds 3001-3010). Each side gets
# pushes of its own size, so that no side's falls outweigh another's.
SIDES = (("front", 180.0, 1.77), ("back", 0.0, 3.16), ("left", -90.0, 1.21), ("right", 90.0, 1.84))
# Mirror symmetry (the sagittal plane): what a feature or joint becomes when left and right trade
# places, as (its counterpart, sign). Roll rates and axes, yaw and sideways terms change sign;
# the gait clock moves half a period. The policy is kept symmetric, so a push from the left is
# met as a push from the right is, mirrored.
MIRRORED_FEATURES = {"gyro_T_radps:x": ("gyro_T_radps:x", -1), "gyro_T_radps:y": ("gyro_T_radps:y", 1),
                     "gyro_T_radps:z": ("gyro_T_radps:z", -1), "accel_T_mps2:x": ("accel_T_mps2:x", 1),
                     "accel_T_mps2:y": ("accel_T_mps2:y", -1), "accel_T_mps2:z": ("accel_T_mps2:z", 1),
                     "foot_contact:left": ("foot_contact:right", 1), "foot_contact:right": ("foot_contact:left", 1),
                     "foot_force_z_n:left": ("foot_force_z_n:right", 1),
                     "foot_force_z_n:right": ("foot_force_z_n:left", 1), "gait_clock:sin": ("gait_clock:sin", -1),
                     "gait_clock:cos": ("gait_clock:cos", -1), "engine_support_foot": ("engine_support_foot", -1),
                     "engine_phase_time_fraction": ("engine_phase_time_fraction", 1)}
MIRRORED_JOINTS = {"LHipRoll": ("RHipRoll", -1), "LHipPitch": ("RHipPitch", 1), "LKneePitch": ("RKneePitch", 1),
                   "LAnklePitch": ("RAnklePitch", 1), "LAnkleRoll": ("RAnkleRoll", -1)}
MIRRORED_JOINTS.update({b: (a, sign) for a, (b, sign) in list(MIRRORED_JOINTS.items())})
# The gate: the residual acts for GATE_HOLD_S from each tick whose gyro roll or pitch rate
# exceeds these (rad/s; the walk alone stays below 0.97 and 1.91 on 10 seeds), and is zero
# otherwise. So the walk without a push is the engine's, bit for bit, and every candidate of an
# iteration meets the push in the same state: only what it does after the push differs.
GATE_ROLL_RATE_RADPS, GATE_PITCH_RATE_RADPS, GATE_HOLD_S = 1.2, 2.2, 1.0
GATE_HOLD_TICKS = int(round(GATE_HOLD_S / 0.02))
GYRO_X = "gyro_T_radps:x"
CLIP = 10.0  # the normalised observation's clip, written into the policy file
RESIDUAL_SCALE_RAD = 0.2
# The features the policy sees: the torso's rates and accelerations, the feet's contacts and
# forces, and where the gait is. The episode time is left out (the push may come at any time),
# and so are the joints: 140 weights instead of 850, few enough for the search to find.
FEATURES = ("gyro_T_radps:", "accel_T_mps2:", "foot_contact:", "foot_force_z_n:", "gait_clock:",
            "engine_support_foot", "engine_phase_time_fraction")
# curve.csv; the checkpoint's curve also keeps the wall time (column 3), which differs between runs.
CURVE_COLUMNS = ("iteration", "episodes", "env_steps", "episode_return", "speed_mps", "fell_share",
                 "perturbed_return", "perturbed_fell_share")


class Normaliser:
    """Running mean and variance of the observation (summed in a fixed order: deterministic)."""

    def __init__(self, size):
        self.count, self.sum, self.sum_sq = 0.0, np.zeros(size), np.zeros(size)

    def add(self, count, total, total_sq):
        self.count += count
        self.sum += total
        self.sum_sq += total_sq

    def mean(self):
        return self.sum / self.count if self.count > 0 else np.zeros_like(self.sum)

    def std(self):
        if self.count < 2:
            return np.ones_like(self.sum)
        var = np.maximum(self.sum_sq / self.count - self.mean() ** 2, 0.0)
        return np.sqrt(var + 1e-8)

    def frozen(self):
        return self.mean(), self.std()


def mirror_matrix(names, mirrored):
    """The signed permutation that maps a vector of `names` to its mirror image (others: zero)."""
    m = np.zeros((len(names), len(names)))
    for i, name in enumerate(names):
        if name in mirrored:
            other, sign = mirrored[name]
            m[names.index(other), i] = sign
    return m


def split_features(x):
    """The split policy's inputs: [relu(x), relu(-x)], so a feature's two signs get weights of their own."""
    return np.concatenate([np.maximum(x, 0.0), np.maximum(-x, 0.0)])


def split_mirror_matrix(mirror):
    """The permutation that mirrors split_features(x), given the signed permutation that mirrors x:
    a feature whose mirror changes sign trades its positive and negative parts."""
    n = mirror.shape[0]
    m = np.zeros((2 * n, 2 * n))
    for j, i in zip(*np.nonzero(mirror)):
        if mirror[j, i] > 0:
            m[j, i] = m[n + j, n + i] = 1.0
        else:
            m[n + j, i] = m[j, n + i] = 1.0
    return m


def play(env, weights, mean, std, seed):
    """One episode of the gated policy (linear, or split: weights on split_features), as
    loop::ResidualPolicyController plays it; returns its return, fall, distance, steps and state
    sums."""
    obs, _ = env.reset(seed=seed)
    gyro = env.observation_names.index(GYRO_X)
    total, total_sq, steps, ret, open_ticks = np.zeros_like(mean), np.zeros_like(mean), 0, 0.0, 0
    zero = np.zeros(weights.shape[0], dtype=np.float32)
    while True:
        total += obs
        total_sq += obs.astype(np.float64) ** 2
        if abs(float(obs[gyro])) > GATE_ROLL_RATE_RADPS or abs(float(obs[gyro + 1])) > GATE_PITCH_RATE_RADPS:
            open_ticks = GATE_HOLD_TICKS
        if open_ticks > 0:
            open_ticks -= 1
            normalised = np.clip((obs - mean) / std, -CLIP, CLIP)
            if weights.shape[1] != normalised.shape[0]:  # split: each feature's two signs apart
                normalised = split_features(normalised)
            action = np.clip(weights @ normalised, -1.0, 1.0).astype(np.float32)
        else:
            action = zero
        obs, reward, terminated, truncated, info = env.step(action)
        ret += reward
        steps += 1
        if terminated or truncated:
            return ret, bool(terminated), info["distance_x_m"], steps, total, total_sq


def run_jobs(pool, envs, jobs, mean, std):
    """jobs: (weights, seed, side); envs[thread][side]; results in job order, whatever the thread count."""
    chunks = [jobs[t::len(envs)] for t in range(len(envs))]

    def worker(t):
        return [play(envs[t][side], w, mean, std, s) for w, s, side in chunks[t]]

    done = list(pool.map(worker, range(len(envs))))
    results = [None] * len(jobs)
    for t, chunk_results in enumerate(done):
        results[t::len(envs)] = chunk_results
    return results


def save_atomically(path, **arrays):
    tmp = path + ".tmp.npz"
    np.savez(tmp, **arrays)
    os.replace(tmp, path)


def export(weights, normaliser, args, iterations, path, features):
    """Writes the policy file. A split policy is two layers: +-1 on each feature with a ReLU (its
    positive and negative parts), then its weights on those."""
    if weights.shape[1] == len(features):
        net = nn.Sequential(nn.Linear(weights.shape[1], weights.shape[0]))
        with torch.no_grad():
            net[0].weight.copy_(torch.from_numpy(weights))
            net[0].bias.zero_()
        kind = "linear"
    else:
        n, used = len(features), np.flatnonzero(features)
        net = nn.Sequential(nn.Linear(n, 2 * len(used)), nn.ReLU(), nn.Linear(2 * len(used), weights.shape[0]))
        parts = np.zeros((2 * len(used), n))
        parts[np.arange(len(used)), used] = 1.0
        parts[len(used) + np.arange(len(used)), used] = -1.0
        with torch.no_grad():
            net[0].weight.copy_(torch.from_numpy(parts))
            net[2].weight.copy_(torch.from_numpy(np.concatenate([weights[:, used], weights[:, n + used]], axis=1)))
            net[0].bias.zero_()
            net[2].bias.zero_()
        kind = "linear to iteration %d, then split by sign" % args.split_after
    header = ("push-residual policy: tools/python/examples/train_push_residual.py --seed %d, %d iterations "
              "(%s, augmented random search)" % (args.seed, iterations, kind))
    mean, std = normaliser.frozen()
    write_policy(path, net, mean, std, task="push-residual", residual="joints", episode_seconds=args.episode_seconds,
                 header=header, residual_joints=naowalk.LEG_JOINTS, residual_scale_rad=RESIDUAL_SCALE_RAD,
                 observation_clip=CLIP, gate_roll_rate_radps=GATE_ROLL_RATE_RADPS,
                 gate_pitch_rate_radps=GATE_PITCH_RATE_RADPS, gate_hold_s=GATE_HOLD_S)


def plot(curve, out, args):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not found: no curve.png", file=sys.stderr)
        return
    c = np.array(curve)
    window = max(1, min(25, len(c) // 10))

    def smooth(y):
        return np.convolve(y, np.ones(window) / window, mode="valid") if len(y) >= window else y

    x = smooth(c[:, 1])
    fig, axes = plt.subplots(3, 1, figsize=(6.4, 7.2), sharex=True)
    for ax, column, label in ((axes[0], 4, "episode return"), (axes[1], 5, "forward speed (m/s)"),
                              (axes[2], 6, "episodes that fell")):
        ax.plot(c[:, 1], c[:, column], color="0.8", lw=0.8)
        ax.plot(x, smooth(c[:, column]), color="C0", label="mean of %d iterations" % window)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="lower right", fontsize=8)
    axes[2].set_xlabel("episodes played")
    axes[0].set_title("Random search on push-residual: pushes of %g-%g x the engine's limit" % tuple(args.push_scale),
                      fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "curve.png"), dpi=120)
    plt.close(fig)


def cli_json(*arguments):
    cli = os.environ.get("NAOWALK", "naowalk")
    done = subprocess.run([cli, *arguments, "--json", "-"], capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError("%s %s: %s" % (cli, " ".join(arguments), done.stderr.strip()))
    return json.loads(done.stdout)


def evaluate(policy_path, seeds, threads):
    """naowalk push's table (seeds 95001-) and the 10 s forward walk's speed (seeds 91001-), with
    and without the policy: the README's figures, on seeds that --seed 0's training never plays
    (600 iterations play 0-4 799, and 999 000-999 015 first)."""
    result = {}
    for name, extra in (("engine", []), ("policy", ["--policy", policy_path])):
        table = cli_json("push", "--params", "walk_forward", "--seeds", str(seeds), "--first-seed", "95001",
                         "--threads", str(threads), "--quiet", *extra)
        speeds = [cli_json("walk", "--scenario", "forward", "--noise", "noise_ga", "--seed", str(s), "--quiet",
                           *extra)["progress_rate"] for s in range(91001, 91001 + seeds)]
        result[name] = {"push": {side: table[side] for side in ("front", "back", "left", "right")},
                        "mean_speed_mps": float(np.mean(speeds))}
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--iterations", type=int, default=600)
    parser.add_argument("--directions", type=int, default=8, help="K: weight-space directions per iteration")
    parser.add_argument("--top", type=int, default=4, help="b: the best directions that step the weights")
    parser.add_argument("--episodes", type=int, default=8, help="E: episodes each candidate plays per iteration")
    parser.add_argument("--step-size", type=float, default=0.01, help="alpha")
    parser.add_argument("--noise", type=float, default=0.02, help="nu: the perturbation's size")
    parser.add_argument("--split-after", type=int, default=0, metavar="N",
                        help="from iteration N on, weigh each feature's positive and negative part apart (0: never)")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--episode-seconds", type=float, default=6.0)
    parser.add_argument("--push-scale", type=float, nargs=2, default=[0.8, 1.8], metavar=("MIN", "MAX"),
                        help="each side's impulses, in units of the engine's limit on that side")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default="out/push_residual")
    parser.add_argument("--resume", action="store_true", help="continue OUT/checkpoint.npz exactly")
    parser.add_argument("--evaluate", type=int, default=0, metavar="SEEDS",
                        help="at the end, measure the push table and speed with and without the policy on SEEDS seeds")
    args = parser.parse_args()
    if args.split_after < 0:
        parser.error("--split-after: expected an iteration >= 0 (0: never), got %d" % args.split_after)
    if not 1 <= args.top <= args.directions:
        parser.error("--top: expected 1 to --directions (%d), got %d" % (args.directions, args.top))
    os.makedirs(args.out, exist_ok=True)

    env_options = dict(noise="noise_ga.yaml", residual="joints", residual_joints=naowalk.LEG_JOINTS,
                       residual_scale_rad=RESIDUAL_SCALE_RAD, episode_seconds=args.episode_seconds,
                       push_earliest_s=2.0, push_latest_s=min(4.0, args.episode_seconds - 0.5), fall_penalty=20.0,
                       tilt_weight=2.0, angular_rate_weight=0.02, push_direction_spread_deg=45.0)
    envs = [[naowalk.Env("push-residual", push_direction_deg=direction, push_min_ns=args.push_scale[0] * limit,
                         push_max_ns=args.push_scale[1] * limit, **env_options) for _, direction, limit in SIDES]
            for _ in range(max(1, args.threads))]
    one = envs[0][0]
    obs_size, action_size = one.observation_space.shape[0], one.action_space.shape[0]
    mask = np.array([name.startswith(FEATURES) for name in one.observation_names], dtype=np.float64)
    mirror_obs = mirror_matrix(list(one.observation_names), MIRRORED_FEATURES)
    mirror_act = mirror_matrix(list(one.action_names), MIRRORED_JOINTS)
    assert np.array_equal(np.diag(mirror_obs @ mirror_obs) != 0, mask != 0), "FEATURES and MIRRORED_FEATURES differ"

    mirror_split = split_mirror_matrix(mirror_obs)

    def symmetric(w):  # the part of w that acts alike on mirrored states: pi(mirror o) = mirror pi(o)
        return 0.5 * (w + mirror_act @ w @ (mirror_obs if w.shape[1] == obs_size else mirror_split))

    weights = np.zeros((action_size, obs_size))  # zero: the engine alone
    normaliser = Normaliser(obs_size)
    curve, first = [], 0
    checkpoint = os.path.join(args.out, "checkpoint.npz")
    if args.resume and os.path.exists(checkpoint):
        state = np.load(checkpoint)
        weights = state["weights"]
        normaliser.count, normaliser.sum, normaliser.sum_sq = float(state["norm_count"]), state["norm_sum"], \
            state["norm_sum_sq"]
        curve = [tuple(row) for row in state["curve"]]
        first = len(curve)
        print("resumed at iteration %d" % first, flush=True)
    episodes_played = int(curve[-1][1]) if curve else 0
    steps_played = int(curve[-1][2]) if curve else 0
    wall_before = float(curve[-1][3]) if curve else 0.0
    start = time.time()
    pool = concurrent.futures.ThreadPoolExecutor(max_workers=len(envs))
    if normaliser.count == 0:  # the states of the engine alone first, so the first perturbations are to scale
        warm_seeds = [args.seed * 1_000_003 + 999_000 + e for e in range(16)]
        for r in run_jobs(pool, envs, [(weights, s, k % len(SIDES)) for k, s in enumerate(warm_seeds)],
                          *normaliser.frozen()):
            normaliser.add(r[3], r[4], r[5])
    for iteration in range(first, args.iterations):
        if 0 < args.split_after <= iteration and weights.shape[1] == obs_size:
            weights = np.concatenate([weights, -weights], axis=1)  # the same policy, split
        split = weights.shape[1] != obs_size
        rng = np.random.default_rng([args.seed, iteration])  # the iteration's own stream: resumes exactly
        deltas = np.array([symmetric(d) for d in rng.standard_normal((args.directions, *weights.shape)) *
                           (np.concatenate([mask, mask]) if split else mask)])
        seeds = [args.seed * 1_000_003 + iteration * args.episodes + e for e in range(args.episodes)]
        mean, std = normaliser.frozen()
        candidates = [weights] + [weights + sign * args.noise * d for d in deltas for sign in (1.0, -1.0)]
        jobs = [(w, s, e % len(SIDES)) for w in candidates for e, s in enumerate(seeds)]
        results = run_jobs(pool, envs, jobs, mean, std)
        returns = np.array([r[0] for r in results]).reshape(len(candidates), args.episodes).mean(1)
        falls = np.array([r[1] for r in results]).reshape(len(candidates), args.episodes)
        distances = np.array([r[2] for r in results]).reshape(len(candidates), args.episodes)
        # The step: the best directions by max(r+, r-), weighted by r+ - r-, over the std of their returns.
        plus, minus = returns[1::2], returns[2::2]
        best = np.argsort(-np.maximum(plus, minus), kind="stable")[:args.top]
        sigma = np.concatenate([plus[best], minus[best]]).std()
        if sigma > 0:
            weights = weights + args.step_size / (args.top * sigma) * np.tensordot(plus[best] - minus[best],
                                                                                    deltas[best], axes=1)
        for r in results:
            normaliser.add(r[3], r[4], r[5])
        episodes_played += len(results)
        steps_played += sum(r[3] for r in results)
        wall = wall_before + time.time() - start
        curve.append((iteration + 1, episodes_played, steps_played, wall, returns[0],
                      distances[0].mean() / args.episode_seconds, falls[0].mean(), returns[1:].mean(),
                      falls[1:].mean()))
        print("iteration %4d  return %7.2f  speed %.3f m/s  fell %3.0f%%  perturbed: return %7.2f fell %3.0f%%  "
              "(%.0f s)" % (iteration + 1, curve[-1][4], curve[-1][5], 100 * curve[-1][6], curve[-1][7],
                            100 * curve[-1][8], wall), flush=True)
        save_atomically(checkpoint, weights=weights, norm_count=normaliser.count, norm_sum=normaliser.sum,
                        norm_sum_sq=normaliser.sum_sq, curve=np.array(curve))
        if (iteration + 1) % 50 == 0:
            export(weights, normaliser, args, iteration + 1,
                   os.path.join(args.out, "policy_%05d.yaml" % (iteration + 1)), mask)
    pool.shutdown()

    with open(os.path.join(args.out, "curve.csv"), "w") as f:
        f.write(",".join(CURVE_COLUMNS) + "\n")
        for row in curve:
            f.write("%d,%d,%d,%.6f,%.6f,%.6f,%.6f,%.6f\n" % (row[:3] + row[4:]))
    plot(curve, args.out, args)
    policy_path = os.path.join(args.out, "policy.yaml")
    export(weights, normaliser, args, len(curve), policy_path, mask)
    print("policy: %s" % policy_path)
    if args.evaluate > 0:
        result = evaluate(policy_path, args.evaluate, args.threads)
        with open(os.path.join(args.out, "result.json"), "w") as f:
            json.dump(result, f, indent=2)
        print(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
