#!/usr/bin/python3
"""PPO (PyTorch) for a residual on the paper's walk engine that keeps it walking when pushed.

    /usr/bin/python3 tools/python/examples/train_push_residual.py [--iterations 200] [--out out/push_residual]
        [--resume] [--seed 0] [--residual step]

Task push-residual (naowalk.VectorEnv on 2 threads, configs/noise_ga.yaml's noise): the engine
walks forward with configs/walk_forward.yaml, and in every episode one push of 0.5-4 N s arrives
from a random direction at 2-5 s. The policy adds its residual (default: the step command, so it
can move where the feet land; --residual joints or step+joints). Reward: forward velocity minus
effort, minus a fall penalty.

Each iteration plays one episode on every environment, from seeds that the iteration's number
fixes, then updates the policy. So the run is the same for a given --seed, and a run resumed
from its checkpoint (--resume, after any interruption) continues exactly: OUT/checkpoint.pt is
written after every iteration (atomically), with the model, the optimiser, the observation
normalisation and the random generators' states.

OUT/ holds the learning curves (curve.csv, curve.png: return, speed and fall rate per
iteration), the policy as a plain file (policy.yaml, naowalk-policy-1: naowalk walk / push /
agent / tune --policy run it in C++), and with --evaluate the push-recovery table and the
walking speed with and without the policy on fresh seeds (result.json), measured by the CLI.
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np
import torch

import naowalk
from ppo_core import ActorCritic, RunningNorm, ppo_update
from naowalk.policy import write_policy

CLIP = 10.0  # the normalised observation's clip, written into the policy file


def save_atomically(state, path):
    tmp = path + ".tmp"
    torch.save(state, tmp)
    os.replace(tmp, path)


def export(model, norm, args, path):
    header = ("push-residual policy: tools/python/examples/train_push_residual.py --seed %d --residual %s, "
              "%d iterations" % (args.seed, args.residual, args.done))
    write_policy(path, model.actor, norm.mean, norm.std(), task="push-residual", residual=args.residual,
                 episode_seconds=args.episode_seconds, header=header, step_scale_x_m=args.step_scales[0],
                 step_scale_y_m=args.step_scales[1], step_scale_theta_rad=args.step_scales[2],
                 residual_scale_rad=args.residual_scale, observation_clip=norm.clip)


def plot(curve, out):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not found: no curve.png", file=sys.stderr)
        return
    c = np.array(curve)
    fig, axes = plt.subplots(3, 1, figsize=(6.4, 7.2), sharex=True)
    for ax, column, label in ((axes[0], 2, "episode return"), (axes[1], 3, "forward speed (m/s)"),
                              (axes[2], 4, "episodes that fell")):
        ax.plot(c[:, 1], c[:, column])
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[2].set_xlabel("environment steps (0.02 s)")
    axes[0].set_title("PPO on push-residual (pushes of 0.5-4 N s)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "curve.png"), dpi=120)
    plt.close(fig)


def cli_json(*arguments):
    cli = os.environ.get("NAOWALK", "naowalk")
    done = subprocess.run([cli, *arguments, "--json", "-"], capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError("%s %s: %s" % (cli, " ".join(arguments), done.stderr.strip()))
    return json.loads(done.stdout)


def evaluate(policy_path, seeds):
    """naowalk push's table and the 10 s forward walk's speed, with and without the policy."""
    result = {}
    for name, extra in (("engine", []), ("policy", ["--policy", policy_path])):
        table = cli_json("push", "--params", "walk_forward", "--seeds", str(seeds), "--first-seed", "5001", *extra)
        speeds = [cli_json("walk", "--scenario", "forward", "--noise", "noise_ga", "--seed", str(s), "--quiet",
                           *extra)["progress_rate"] for s in range(7001, 7001 + seeds)]
        result[name] = {"push": table, "mean_speed_mps": float(np.mean(speeds))}
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--iterations", type=int, default=200)
    parser.add_argument("--envs", type=int, default=8)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--episode-seconds", type=float, default=8.0)
    parser.add_argument("--residual", choices=naowalk.RESIDUALS, default="step")
    parser.add_argument("--step-scales", type=float, nargs=3, default=[0.03, 0.04, 0.05],
                        metavar=("X_M", "Y_M", "THETA_RAD"))
    parser.add_argument("--residual-scale", type=float, default=0.1, help="joint residual: rad per unit action")
    parser.add_argument("--epochs", type=int, default=4)
    parser.add_argument("--minibatch", type=int, default=512)
    parser.add_argument("--lr", type=float, default=3e-4)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default="out/push_residual")
    parser.add_argument("--resume", action="store_true", help="continue OUT/checkpoint.pt exactly")
    parser.add_argument("--evaluate", type=int, default=0, metavar="SEEDS",
                        help="at the end, measure the push table and speed with and without the policy on SEEDS seeds")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)

    torch.set_num_threads(1)  # the simulator has the cores
    env_options = dict(noise="noise_ga.yaml", residual=args.residual, residual_scale_rad=args.residual_scale,
                       step_scale_x_m=args.step_scales[0], step_scale_y_m=args.step_scales[1],
                       step_scale_theta_rad=args.step_scales[2], episode_seconds=args.episode_seconds)
    vec = naowalk.VectorEnv(args.envs, "push-residual", threads=args.threads, **env_options)
    obs_size, action_size = vec.single_observation_space.shape[0], vec.single_action_space.shape[0]
    torch.manual_seed(args.seed)
    model = ActorCritic(obs_size, action_size)
    optimizer = torch.optim.Adam(model.parameters(), lr=args.lr)
    norm = RunningNorm(obs_size, clip=CLIP)
    curve, first = [], 0
    checkpoint = os.path.join(args.out, "checkpoint.pt")
    if args.resume and os.path.exists(checkpoint):
        state = torch.load(checkpoint, weights_only=False)
        model.load_state_dict(state["model"])
        optimizer.load_state_dict(state["optimizer"])
        norm.mean, norm.var, norm.count = state["norm"]
        curve, first = state["curve"], state["iteration"]
        torch.set_rng_state(state["torch_rng"])
        print("resumed at iteration %d" % first, flush=True)
    gamma, lam, clip = 0.99, 0.95, 0.2
    T, N = int(round(args.episode_seconds / 0.02)), args.envs
    start = time.time()
    for iteration in range(first, args.iterations):
        # One episode per environment, from the iteration's own seeds.
        obs, _ = vec.reset(seed=args.seed * 1_000_003 + iteration * N)
        norm.update(obs)
        buf_obs = np.zeros((T, N, obs_size), np.float32)
        buf_act = np.zeros((T, N, action_size), np.float32)
        buf_logp, buf_rew, buf_live = (np.zeros((T, N), np.float32) for _ in range(3))
        buf_val = np.zeros((T + 1, N), np.float32)
        alive = np.ones(N, bool)
        returns, distance, fell = np.zeros(N), np.zeros(N), np.zeros(N, bool)
        for t in range(T):
            o = norm(obs)
            with torch.no_grad():
                ot = torch.from_numpy(o)
                dist = model.distribution(ot)
                action = dist.sample()
                buf_logp[t] = dist.log_prob(action).sum(-1).numpy()
                buf_val[t] = model.value(ot).numpy()
            buf_obs[t], buf_act[t], buf_live[t] = o, action.numpy(), alive
            obs, reward, terminated, truncated, info = vec.step(action.clamp(-1, 1).numpy())
            buf_rew[t] = np.where(alive, reward, 0.0)
            returns += buf_rew[t]
            ended = (terminated | truncated) & alive
            if ended.any():
                distance[ended] = info["episode_distance_x_m"][ended]
                fell |= terminated & alive
            alive &= ~(terminated | truncated)  # the vector auto-resets: what follows is not this episode
            if alive.any():
                norm.update(obs[alive])
        # Generalised advantage estimation within each episode (no bootstrap: it ended or timed out at T).
        adv = np.zeros((T, N), np.float32)
        gae = np.zeros(N, np.float32)
        for t in reversed(range(T)):
            nxt = buf_val[t + 1] * (buf_live[t + 1] if t + 1 < T else 0.0)
            delta = buf_rew[t] + gamma * nxt - buf_val[t]
            gae = (delta + gamma * lam * gae * (buf_live[t + 1] if t + 1 < T else 0.0)) * buf_live[t]
            adv[t] = gae
        ret = adv + buf_val[:T]
        live = buf_live.reshape(-1) > 0
        b_obs = torch.from_numpy(buf_obs.reshape(T * N, -1)[live])
        b_act = torch.from_numpy(buf_act.reshape(T * N, -1)[live])
        b_logp, b_adv, b_ret = (torch.from_numpy(x.reshape(-1)[live]) for x in (buf_logp, adv, ret))
        ppo_update(model, optimizer, b_obs, b_act, b_logp, b_adv, b_ret, args.epochs, args.minibatch, clip)
        curve.append((iteration + 1, (iteration + 1) * T * N, float(returns.mean()),
                      float(distance.mean() / args.episode_seconds), float(fell.mean())))
        print("iteration %4d  return %7.2f  speed %.3f m/s  fell %3.0f%%  (%.0f s)" %
              (iteration + 1, curve[-1][2], curve[-1][3], 100 * curve[-1][4], time.time() - start), flush=True)
        save_atomically({"model": model.state_dict(), "optimizer": optimizer.state_dict(),
                         "norm": (norm.mean, norm.var, norm.count), "curve": curve, "iteration": iteration + 1,
                         "torch_rng": torch.get_rng_state(), "args": vars(args)}, checkpoint)

    args.done = len(curve)
    with open(os.path.join(args.out, "curve.csv"), "w") as f:
        f.write("iteration,env_steps,episode_return,speed_mps,fell_share\n")
        for row in curve:
            f.write("%d,%d,%.6f,%.6f,%.6f\n" % row)
    plot(curve, args.out)
    policy_path = os.path.join(args.out, "policy.yaml")
    export(model, norm, args, policy_path)
    print("policy: %s" % policy_path)
    if args.evaluate > 0:
        result = evaluate(policy_path, args.evaluate)
        with open(os.path.join(args.out, "result.json"), "w") as f:
            json.dump(result, f, indent=2)
        print(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
