#!/usr/bin/python3
"""A tiny policy search: the cross-entropy method (numpy only) on fathom's
velocity-tracking task, a linear policy a = clip(W obs + b), 32 candidates
each on the same 4 random velocity commands (128 envs in parallel). Writes the learning curve to cem_learning_curve.png (matplotlib, if
installed) and prints it.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/cem_velocity_tracking.py [--iters 15]
"""
import argparse
import os
import sys

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
try:
    import fathom
except ImportError:  # not installed and no PYTHONPATH: the default build tree
    sys.path.insert(0, os.path.join(ROOT, "build", "python"))
    import fathom


def evaluate(env, params, episode_steps, seed, cmds):
    """Mean return of each candidate policy (params: (C, P)) over the same
    velocity commands `cmds` (K, 4) for every candidate (common random
    numbers: env c * K + j runs candidate c on command j)."""
    per_candidate = len(cmds)
    n = env.num_envs
    obs_dim = env.single_observation_space.shape[0]
    act_dim = env.single_action_space.shape[0]
    params = np.repeat(params, per_candidate, axis=0)
    W = params[:, : obs_dim * act_dim].reshape(n, act_dim, obs_dim)
    b = params[:, obs_dim * act_dim:]
    obs, _ = env.reset(seed=seed)
    env.task.cmd[:] = np.tile(cmds, (n // per_candidate, 1))
    obs = np.zeros((n,) + env.single_observation_space.shape)
    env.task.observe(env.raw_state, obs)
    total = np.zeros(n)
    alive = np.ones(n, dtype=bool)
    for _ in range(episode_steps):
        a = np.clip(np.einsum("nao,no->na", W, obs) + b, -1, 1)
        obs, r, term, trunc, _ = env.step(a)
        total += r * alive
        alive &= ~(term | trunc)
    return total.reshape(-1, per_candidate).mean(1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--iters", type=int, default=15)
    ap.add_argument("--envs", type=int, default=128, help="a multiple of 4: 4 commands per candidate")
    ap.add_argument("--episode", type=float, default=10.0, help="episode seconds")
    ap.add_argument("--out", default="cem_learning_curve.png")
    args = ap.parse_args()
    env = fathom.VectorEnv(num_envs=args.envs, seed=0, task="velocity_tracking",
                           overrides={"physics.step": 0.002})
    steps = int(round(args.episode * env.control_rate))
    env.max_episode_steps = steps + 1
    obs_dim = env.single_observation_space.shape[0]
    act_dim = env.single_action_space.shape[0]
    P = obs_dim * act_dim + act_dim
    rng = np.random.default_rng(0)
    mean, std = np.zeros(P), np.full(P, 0.15)
    per = 4
    cands = args.envs // per
    train = rng.uniform(env.task.low, env.task.high, (per, 4))     # the commands every candidate is scored on
    test = np.random.default_rng(99).uniform(env.task.low, env.task.high, (per, 4))  # held out
    n_elite = max(2, cands // 5)
    curve = []
    for it in range(args.iters):
        params = mean + std * rng.standard_normal((cands, P))
        params[0] = mean  # the current mean, evaluated alongside
        returns = evaluate(env, params, steps, 1000 + it, train)
        elite = params[np.argsort(returns)[-n_elite:]]
        mean, std = elite.mean(0), elite.std(0) + 0.01
        curve.append((returns[0], returns.max(), np.sort(returns)[-n_elite:].mean()))
        print("iter %2d  mean policy %8.2f  best %8.2f  elite %8.2f" % ((it,) + curve[-1]), flush=True)
    final = evaluate(env, np.stack([mean, np.zeros(P)] + [mean] * (cands - 2)), steps, 5000, test)
    print("held-out commands: learned policy %.2f, zero policy %.2f (max %d)" % (final[0], final[1], steps))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        c = np.array(curve)
        plt.figure(figsize=(6, 3.5))
        plt.plot(c[:, 0], label="mean policy")
        plt.plot(c[:, 2], label="elite mean")
        plt.xlabel("CEM iteration")
        plt.ylabel("episode return (%g s)" % args.episode)
        plt.title("velocity tracking, %d envs, linear policy" % args.envs)
        plt.legend()
        plt.tight_layout()
        plt.savefig(args.out, dpi=110)
        print("learning curve ->", args.out)
    except ImportError:
        print("matplotlib not installed: no PNG")


if __name__ == "__main__":
    main()
