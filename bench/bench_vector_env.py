#!/usr/bin/python3
"""Throughput of fathom.VectorEnv (issue 13's numbers; a benchmark, not a test).

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_vector_env.py [--step S] [--seconds 2] [--sizes 1,64,256,1024]

World: worlds/python/rov_thrusters.world (BlueROV2 Heavy, hydrodynamics, restoring,
eight thrusters with first-order rotor dynamics), random thrust commands at 10 Hz,
at the world's physics step (20 ms, RK4: the step tests/sim/test_integrator.cc,
ThrustersWithin0p1PercentAtThePythonBenchmarkStep, keeps within 0.1 % of the
reference) unless --step says otherwise.
Reports, per N and thread count: vehicle-steps/s (physics steps x vehicles per wall
second), the aggregate real-time factor (simulated vehicle-seconds per wall second),
the speed-up from one thread to two, Python's share of VectorEnv.step() at N = 64, the
per-vehicle-step cost of a 100-vehicle world against a one-vehicle world, and where a
physics step's time goes (each plugin added in turn).
"""
import argparse
import os
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
try:
    import fathom
except ImportError:  # not installed and no PYTHONPATH: the default build tree
    sys.path.insert(0, os.path.join(ROOT, "build", "python"))
    import fathom

WORLD = os.path.join(ROOT, "worlds", "python", "rov_thrusters.world")
URDF = os.path.join(ROOT, "models", "bluerov2_heavy", "bluerov2_heavy.urdf")


def step_overrides(step):
    return {"physics.step": step} if step else {}


def vector_rate(n, threads, step, seconds):
    env = fathom.VectorEnv(WORLD, num_envs=n, action="thrust", control_rate=10, threads=threads,
                           overrides=step_overrides(step), max_episode_steps=10**9)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    a = rng.uniform(-20, 20, (n, 8))
    env.step(a)  # warm up
    k, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        env.step(a)
        k += 1
    wall = time.perf_counter() - t0
    steps = k * env._core.period * n
    return steps / wall, steps * env._core.dt / wall, env


class _TimedCore:
    """Delegates to the C++ core, timing its step() inside VectorEnv.step()."""

    def __init__(self, core):
        self._c, self.t = core, 0.0

    def step(self):
        t0 = time.perf_counter()
        self._c.step()
        self.t += time.perf_counter() - t0

    def __getattr__(self, name):
        return getattr(self._c, name)


def python_share(n, step, iters, task=None):
    kw = dict(task=task) if task else dict(world=WORLD, action="thrust", control_rate=10)
    env = fathom.VectorEnv(num_envs=n, overrides=step_overrides(step), max_episode_steps=10**9, **kw)
    env.reset(seed=0)
    a = np.random.default_rng(0).uniform(-1 if task else -20, 1 if task else 20,
                                         (n,) + env.single_action_space.shape)
    env.step(a)
    timed = _TimedCore(env._core)
    env._core = timed
    t0 = time.perf_counter()
    for _ in range(iters):
        env.step(a)
    t_all = time.perf_counter() - t0
    return (t_all - timed.t) / t_all, t_all / iters, timed.t / iters


def world_with(n_vehicles, plugins, step, path):
    rows = ['<?xml version="1.0"?>', '<world name="bench" seed="1">',
            '  <physics step="%r" duration="100000"/>' % step, '  <log rate="10"/>']
    for i in range(n_vehicles):
        rows.append('  <vehicle name="rov%d" model="%s">' % (i, URDF))
        rows.append('    <pose xyz="%g %g 20" rpy="0 0 0"/>' % (3.0 * (i % 10), 3.0 * (i // 10)))
        rows += ["    " + p for p in plugins]
        rows.append("  </vehicle>")
    rows.append("</world>")
    with open(path, "w") as f:
        f.write("\n".join(rows) + "\n")
    return path


def world_step_cost(path, n_vehicles, seconds):
    w = fathom.World(path)
    for i in range(n_vehicles):
        if "thrusters" in open(path).read():
            w.set_thrust(i, np.array([5.0, 5.0, 5.0, 5.0, 0, 0, 0, 0]))  # rotors turning, no net force: the vehicles stay apart and submerged
    w.step(100)
    k, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        w.step(200)
        k += 200
    return (time.perf_counter() - t0) / (k * n_vehicles)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--step", type=float, default=None, help="physics step, s (default: the world's)")
    ap.add_argument("--seconds", type=float, default=2.0, help="wall seconds per measurement")
    ap.add_argument("--sizes", default="1,64,256,1024")
    args = ap.parse_args()
    cores = os.cpu_count()
    if args.step is None:
        args.step = fathom.World(WORLD).dt
    # One vehicle against 100 in one world, first, in a process that has not run the vector envs
    # yet (after them, single runs of this pair varied between 1.27x and 1.6x), as 3 pairs.
    d = tempfile.mkdtemp()
    full = ['<plugin file="thrusters" command="thrust"/>', '<plugin file="hydrodynamics"/>', '<plugin file="restoring"/>']
    pairs = []
    for _ in range(3):
        c1 = world_step_cost(world_with(1, full, args.step, os.path.join(d, "one.world")), 1, args.seconds)
        c100 = world_step_cost(world_with(100, full, args.step, os.path.join(d, "hundred.world")), 100, args.seconds)
        pairs.append((c1, c100))
    c1, c100 = sorted(pairs, key=lambda p: p[1] / p[0])[1]
    ranges = "1: %.3g-%.3g us, 100: %.3g-%.3g us" % (min(p[0] for p in pairs) * 1e6, max(p[0] for p in pairs) * 1e6,
                                                      min(p[1] for p in pairs) * 1e6, max(p[1] for p in pairs) * 1e6)
    per_vehicle = (c1 * 1e6, c100 * 1e6, c100 / c1, ranges)
    print("fathom.VectorEnv on %d cores, physics step %g s, thrust actions at 10 Hz" % (cores, args.step))
    print("| N | threads | vehicle-steps/s | aggregate RTF (vehicle-s per s) | speed-up 1->2 threads |")
    print("|---|---|---|---|---|")
    for n in [int(s) for s in args.sizes.split(",")]:
        r1, rtf1, _ = vector_rate(n, 1, args.step, args.seconds)
        print("| %d | 1 | %.3g | %.0f | |" % (n, r1, rtf1))
        if n > 1 and cores and cores > 1:
            r2, rtf2, _ = vector_rate(n, 2, args.step, args.seconds)
            print("| %d | 2 | %.3g | %.0f | %.2fx |" % (n, r2, rtf2, r2 / r1))
        sys.stdout.flush()
    for task in (None, "velocity_tracking"):
        share, t_all, t_core = python_share(64, args.step, 30, task)
        print("\nN = 64, %s: VectorEnv.step() %.3g ms, of which C++ (GIL released) %.3g ms: Python's share %.2f %%"
              % (task or "raw thrust actions", t_all * 1e3, t_core * 1e3, 100 * share))

    print("\nper vehicle-step: 1 vehicle %.3g us, 100 vehicles in one world %.3g us (%.2fx; median of 3 pairs,"
          " measured first, before any VectorEnv: the ranges %s)" % per_vehicle)

    print("\nwhere a physics step goes (one vehicle, World.step):")
    print("| configuration | us per step | added |")
    print("|---|---|---|")
    prev = None
    for label, plugins in [("rigid body only (Bullet + host solve)", []),
                           ("+ hydrodynamics", full[1:2]),
                           ("+ restoring", full[1:3]),
                           ("+ thrusters (8, rotor dynamics)", full)]:
        c = world_step_cost(world_with(1, plugins, args.step, os.path.join(d, "p.world")), 1, args.seconds)
        print("| %s | %.3g | %s |" % (label, c * 1e6, "" if prev is None else "%.3g" % ((c - prev) * 1e6)))
        prev = c


if __name__ == "__main__":
    main()
