#!/usr/bin/python3
"""A compact PPO (PyTorch) that learns a residual on top of the paper's walk engine.

    /usr/bin/python3 tools/python/examples/ppo_walk.py [--residual step] [--iterations 150] [--out out/ppo]

Task walk-residual (naowalk.VectorEnv, sensor and beam noise of configs/noise_ga.yaml): the
engine walks forward with configs/walk_forward.yaml and the policy modulates it:
  --residual step (default)  offsets of the step command (x, y, theta; --step-scales, default
                             +-0.03 m, +-0.03 m, +-0.02 rad), which the engine takes at each step start;
  --residual joints          offsets of its joint targets (--residual-scale rad; all 22 joints,
                             or --joints sagittal: the six sagittal leg joints);
  --residual step+joints     both.
Reward: forward velocity minus effort and fall penalties. At the end the deterministic policy
and the engine alone (zero action) walk the 10 s forward scenario on the same evaluation seeds
(1000..., not used in training); out/ppo/ holds the learning curve (curve.csv, curve.png), the
result (result.json) and the policy (policy.pt).
"""
import argparse
import json
import os
import sys
import time

import numpy as np
import torch

import naowalk
from ppo_core import ActorCritic, RunningNorm, ppo_update


def evaluate(policy, norm, seeds, seconds, env_options):
    """Mean forward speed (m/s), falls, every speed and the mean action over `seeds` of the
    deterministic policy (None: the engine alone)."""
    speeds, falls, actions = [], 0, []
    env = naowalk.Env("walk-residual", episode_seconds=seconds, **env_options)
    for seed in seeds:
        obs, _ = env.reset(seed=int(seed))
        while True:
            if policy is None:
                action = np.zeros(env.action_space.shape, np.float32)
            else:
                with torch.no_grad():
                    action = policy.actor(torch.from_numpy(norm(obs[None])))[0].clamp(-1, 1).numpy()
            actions.append(action)
            obs, _, terminated, truncated, info = env.step(action)
            if terminated or truncated:
                break
        falls += int(terminated)
        speeds.append(info["distance_x_m"] / info["time_s"])
    return float(np.mean(speeds)), falls, speeds, np.mean(actions, 0).tolist()


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--iterations", type=int, default=150)
    parser.add_argument("--envs", type=int, default=8)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--steps-per-env", type=int, default=128, help="rollout length per iteration")
    parser.add_argument("--episode-seconds", type=float, default=10.0)
    parser.add_argument("--residual", choices=naowalk.RESIDUALS, default="step",
                        help="what the action moves: the step command, the joint targets or both")
    parser.add_argument("--step-scales", type=float, nargs=3, default=[0.03, 0.03, 0.02], metavar=("X_M", "Y_M", "THETA_RAD"),
                        help="step residual: offset per unit action of step x (m), y (m) and turn (rad); the small turn "
                             "keeps exploration from walking the robot off its heading")
    parser.add_argument("--residual-scale", type=float, default=0.1, help="joint residual: rad per unit action")
    parser.add_argument("--joints", choices=["sagittal", "all"], default="all",
                        help="the residual's joints: hip, knee and ankle pitch of both legs, or all 22")
    parser.add_argument("--epochs", type=int, default=4)
    parser.add_argument("--minibatch", type=int, default=256)
    parser.add_argument("--lr", type=float, default=None, help="Adam step (default 3e-4 for step, 1e-3 for joints)")
    parser.add_argument("--init-log-std", type=float, default=None,
                        help="initial exploration (log of the action std; default -1 for step, -1.6 for joints); "
                             "larger explores more and, on joints, falls more")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--eval-seeds", type=int, default=10, help="evaluation episodes (seeds 1000...)")
    parser.add_argument("--eval-seconds", type=float, default=10.0)
    parser.add_argument("--out", default="out/ppo")
    args = parser.parse_args()

    torch.manual_seed(args.seed)
    torch.set_num_threads(1)  # the simulator has the cores
    if args.lr is None:
        args.lr = 3e-4 if args.residual == "step" else 1e-3
    if args.init_log_std is None:
        args.init_log_std = -1.0 if args.residual == "step" else -1.6
    env_options = dict(noise="noise_ga.yaml", residual=args.residual, residual_scale_rad=args.residual_scale,
                       step_scale_x_m=args.step_scales[0], step_scale_y_m=args.step_scales[1],
                       step_scale_theta_rad=args.step_scales[2],
                       residual_joints=naowalk.SAGITTAL_LEG_JOINTS
                       if args.joints == "sagittal" and args.residual != "step" else None)
    vec = naowalk.VectorEnv(args.envs, "walk-residual", threads=args.threads, episode_seconds=args.episode_seconds,
                            **env_options)
    obs_size, action_size = vec.single_observation_space.shape[0], vec.single_action_space.shape[0]
    model = ActorCritic(obs_size, action_size, log_std=args.init_log_std)
    optimizer = torch.optim.Adam(model.parameters(), lr=args.lr)
    norm = RunningNorm(obs_size)
    gamma, lam, clip = 0.99, 0.95, 0.2
    T, N = args.steps_per_env, args.envs

    obs, _ = vec.reset(seed=args.seed)
    norm.update(obs)
    curve = []  # iteration, env steps, mean episode speed, mean return, episodes
    recent_speeds, recent_returns = [], []
    start = time.time()
    for iteration in range(args.iterations):
        buf_obs = np.zeros((T, N, obs_size), np.float32)
        buf_act = np.zeros((T, N, action_size), np.float32)
        buf_logp = np.zeros((T, N), np.float32)
        buf_val = np.zeros((T + 1, N), np.float32)
        buf_rew = np.zeros((T, N), np.float32)
        buf_done = np.zeros((T, N), np.float32)
        for t in range(T):
            o = norm(obs)
            with torch.no_grad():
                ot = torch.from_numpy(o)
                dist = model.distribution(ot)
                action = dist.sample()
                buf_logp[t] = dist.log_prob(action).sum(-1).numpy()
                buf_val[t] = model.value(ot).numpy()
            buf_obs[t], buf_act[t] = o, action.numpy()
            obs, reward, terminated, truncated, info = vec.step(action.clamp(-1, 1).numpy())
            reward = reward.astype(np.float32)
            if truncated.any():  # bootstrap through the time limit from the episode's last observation
                with torch.no_grad():
                    last = model.value(torch.from_numpy(norm(info["final_observation"]))).numpy()
                reward = reward + gamma * last * truncated
            buf_rew[t], buf_done[t] = reward, (terminated | truncated)
            if info:
                done = info["_final_observation"]
                recent_speeds += list(info["episode_distance_x_m"][done] / (info["episode_length"][done] * 0.02))
                recent_returns += list(info["episode_return"][done])
            norm.update(obs)
        with torch.no_grad():
            buf_val[T] = model.value(torch.from_numpy(norm(obs))).numpy()
        # Generalised advantage estimation.
        adv = np.zeros((T, N), np.float32)
        gae = np.zeros(N, np.float32)
        for t in reversed(range(T)):
            not_done = 1.0 - buf_done[t]
            delta = buf_rew[t] + gamma * buf_val[t + 1] * not_done - buf_val[t]
            gae = delta + gamma * lam * not_done * gae
            adv[t] = gae
        ret = adv + buf_val[:T]
        b_obs, b_act = torch.from_numpy(buf_obs.reshape(T * N, -1)), torch.from_numpy(buf_act.reshape(T * N, -1))
        b_logp, b_adv, b_ret = (torch.from_numpy(x.reshape(-1)) for x in (buf_logp, adv, ret))
        ppo_update(model, optimizer, b_obs, b_act, b_logp, b_adv, b_ret, args.epochs, args.minibatch, clip)
        if recent_speeds:
            curve.append((iteration + 1, (iteration + 1) * T * N, float(np.mean(recent_speeds)),
                          float(np.mean(recent_returns)), len(recent_speeds)))
            print("iteration %4d  steps %7d  episode speed %.4f m/s  return %7.2f  (%d episodes, %.0f s)" %
                  (curve[-1][0], curve[-1][1], curve[-1][2], curve[-1][3], curve[-1][4], time.time() - start),
                  flush=True)
            recent_speeds, recent_returns = [], []

    seeds = range(1000, 1000 + args.eval_seeds)
    base_speed, base_falls, base_all, _ = evaluate(None, norm, seeds, args.eval_seconds, env_options)
    learned_speed, learned_falls, learned_all, mean_action = evaluate(model, norm, seeds, args.eval_seconds,
                                                                      env_options)
    result = {
        "engine_alone_speed_mps": base_speed, "engine_alone_falls": base_falls,
        "with_residual_speed_mps": learned_speed, "with_residual_falls": learned_falls,
        "improvement": learned_speed / base_speed - 1.0 if base_speed > 0 else None,
        "eval_seeds": list(seeds), "eval_seconds": args.eval_seconds,
        "engine_alone_speeds": base_all, "with_residual_speeds": learned_all,
        "seeds_faster": int(sum(a > b for a, b in zip(learned_all, base_all))),
        "mean_action": dict(zip(vec.action_names, mean_action)),
        "iterations": args.iterations, "env_steps": args.iterations * T * N, "wall_s": time.time() - start,
        "args": vars(args),
    }
    print("forward speed over %d seeds, %.0f s: engine alone %.4f m/s (%d falls), with the learned residual "
          "%.4f m/s (%d falls), faster on %d seeds; mean action %s" %
          (len(seeds), args.eval_seconds, base_speed, base_falls, learned_speed, learned_falls, result["seeds_faster"],
           np.round(mean_action[:3], 3)))

    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "result.json"), "w") as f:
        json.dump(result, f, indent=2)
    with open(os.path.join(args.out, "curve.csv"), "w") as f:
        f.write("iteration,env_steps,episode_speed_mps,episode_return,episodes\n")
        for row in curve:
            f.write("%d,%d,%.6f,%.6f,%d\n" % row)
    torch.save({"model": model.state_dict(), "obs_mean": norm.mean, "obs_var": norm.var}, os.path.join(args.out, "policy.pt"))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6.4, 3.6))
        if curve:
            c = np.array(curve)
            ax.plot(c[:, 1], c[:, 2], label="training episodes (noise, stochastic policy)")
        ax.axhline(base_speed, color="grey", linestyle="--", label="engine alone, eval %.3f m/s" % base_speed)
        ax.axhline(learned_speed, color="tab:green", linestyle=":", label="with residual, eval %.3f m/s" % learned_speed)
        ax.set_xlabel("environment steps (0.02 s)")
        ax.set_ylabel("forward speed (m/s)")
        ax.set_title("PPO on the paper's walk engine (walk-residual, residual=%s)" % args.residual)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(args.out, "curve.png"), dpi=120)
    except ImportError:
        print("matplotlib not found: no curve.png", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
