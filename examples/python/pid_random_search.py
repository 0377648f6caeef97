#!/usr/bin/python3
"""Tuning a PID by random search with a vector environment: each of N envs
runs the station-keeping task with its own PID gains (surge, sway, heave,
yaw on the position and heading errors, computed in numpy for all envs at
once); the best gains seen are kept and sampled around.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/pid_random_search.py [--rounds 6]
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


def episode(env, gains, seconds, seed):
    """Return of each env with gains (N, 3): kp, ki, kd shared by x, y, z and (scaled) yaw."""
    obs, _ = env.reset(seed=seed)
    n = env.num_envs
    integ = np.zeros((n, 4))
    total = np.zeros(n)
    alive = np.ones(n, dtype=bool)
    dt = env.control_dt
    scale = env.task.scale
    for _ in range(int(round(seconds / dt))):
        x = env.raw_state                     # measured state (N, 12)
        e_ned = -obs[:, 0:3]                  # target - position, NED
        psi = x[:, 5]
        c, s = np.cos(psi), np.sin(psi)
        e_body = np.stack([c * e_ned[:, 0] + s * e_ned[:, 1], -s * e_ned[:, 0] + c * e_ned[:, 1], e_ned[:, 2]], 1)
        e = np.concatenate([e_body, -np.arctan2(obs[:, 3:4], obs[:, 4:5])], 1)
        rates = x[:, [6, 7, 8, 11]]
        integ = np.clip(integ + e * dt, -2, 2)
        u = gains[:, 0:1] * e + gains[:, 1:2] * integ - gains[:, 2:3] * rates
        obs, r, term, trunc, _ = env.step(np.clip(u / scale * np.array([1, 1, 1, 4]), -1, 1))
        total += r * alive
        alive &= ~(term | trunc)
    return total


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=6)
    ap.add_argument("--envs", type=int, default=32)
    ap.add_argument("--seconds", type=float, default=15.0)
    args = ap.parse_args()
    env = fathom.VectorEnv(num_envs=args.envs, seed=0, task="station_keeping", overrides={"physics.step": 0.002})
    rng = np.random.default_rng(1)
    best, best_ret = np.array([50.0, 2.0, 50.0]), -np.inf
    spread = 1.0
    for k in range(args.rounds):
        gains = best * np.exp(spread * rng.standard_normal((args.envs, 3)))
        gains[0] = best
        ret = episode(env, gains, args.seconds, seed=k)
        i = int(np.argmax(ret))
        if ret[i] > best_ret:
            best, best_ret = gains[i].copy(), ret[i]
        spread *= 0.7
        print("round %d: best return %.2f with kp %.1f ki %.2f kd %.1f (mean of round %.2f)"
              % (k, best_ret, best[0], best[1], best[2], ret.mean()), flush=True)


if __name__ == "__main__":
    main()
