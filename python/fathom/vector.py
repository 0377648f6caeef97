"""fathom.VectorEnv: N worlds stepped together in C++ (threads, GIL released),
following Gymnasium's vector API without requiring gymnasium.

    env = fathom.VectorEnv("worlds/python/velocity_tracking.world", num_envs=64, seed=0,
                           task="velocity_tracking")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(actions)   # actions: (num_envs, action_dim)

Autoreset: an env that terminates or is truncated is reset inside the same
step() call (the old Gymnasium / Stable-Baselines convention); its last
observation is in info["final_observation"][i] and its episode info in
info["final_info"][i]; the returned obs row is the new episode's first.

Determinism: env i's episode with info["seed"][i] and info["randomized"][i]
is, bit for bit, World(world, seed=info["seed"][i], overrides=base overrides
+ randomized values) driven by the same actions at the same control rate.
"""
import numpy as np

from . import _fathom
from . import tasks as _tasks

try:  # use gymnasium's spaces when it is importable
    import gymnasium as _gym
except ImportError:  # pragma: no cover - depends on the machine
    _gym = None


class Box:
    """A box of float64 values (gymnasium.spaces.Box's essentials)."""

    def __init__(self, low, high, shape=None, dtype=np.float64):
        shape = tuple(shape) if shape is not None else np.shape(low)
        self.low = np.broadcast_to(np.asarray(low, dtype=dtype), shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=dtype), shape).copy()
        self.shape = shape
        self.dtype = np.dtype(dtype)

    def sample(self, rng=None):
        rng = rng if rng is not None else np.random.default_rng()
        lo = np.where(np.isfinite(self.low), self.low, -1.0)
        hi = np.where(np.isfinite(self.high), self.high, 1.0)
        return rng.uniform(lo, hi).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self):
        return "Box(%s, %s)" % (self.shape, self.dtype)


def _box(low, high, shape):
    if _gym is not None:
        return _gym.spaces.Box(low=np.broadcast_to(low, shape).astype(np.float64),
                               high=np.broadcast_to(high, shape).astype(np.float64), dtype=np.float64)
    return Box(low, high, shape)


def sample_distribution(dist, rng):
    """One value of a randomization entry: ("uniform", lo, hi), ("normal", mean, std),
    ("loguniform", lo, hi), ("choice", [values]), a plain (lo, hi) pair (uniform),
    a constant, or a callable rng -> value. lo/hi may be sequences (a vector value)."""
    if callable(dist):
        return dist(rng)
    if isinstance(dist, (tuple, list)) and dist and isinstance(dist[0], str):
        kind, args = dist[0], dist[1:]
        if kind == "uniform":
            return rng.uniform(np.asarray(args[0], float), np.asarray(args[1], float))
        if kind == "normal":
            return rng.normal(np.asarray(args[0], float), np.asarray(args[1], float))
        if kind == "loguniform":
            return np.exp(rng.uniform(np.log(np.asarray(args[0], float)), np.log(np.asarray(args[1], float))))
        if kind == "choice":
            opts = list(args[0])
            return opts[int(rng.integers(len(opts)))]
        raise _fathom.InputError("randomize: unknown distribution %r (uniform, normal, loguniform, choice)" % kind)
    if isinstance(dist, (tuple, list)) and len(dist) == 2:
        return rng.uniform(np.asarray(dist[0], float), np.asarray(dist[1], float))
    return dist


def _plain(v):
    v = np.asarray(v)
    return v.item() if v.ndim == 0 else v.tolist()


class VectorEnv:
    """`VectorEnv(world=None, num_envs=1, seed=None, randomize=None, task=None, overrides=None,
    action=None, dofs=None, control_rate=None, max_episode_steps=None, threads=None)`

    world: a world file (default: the task's). task: a name in fathom.tasks.TASKS, a
    Task instance, or None (raw: obs = the true 12-state, reward 0, actions = `action`
    commands as given). randomize: {--set path: distribution} sampled per env at every
    reset (sample_distribution says which forms), the values in info["randomized"].
    action: "wrench" (6 per env, on `dofs`) or "thrust" (one per thruster), default
    the task's. control_rate: actions per simulated second (each held 1/rate s).
    threads: worker threads (default: every core)."""

    metadata = {"autoreset_mode": "same-step"}

    def __init__(self, world=None, num_envs=1, seed=None, randomize=None, task=None, overrides=None,
                 action=None, dofs=None, control_rate=None, max_episode_steps=None, threads=None):
        from . import overrides_list
        if isinstance(task, str):
            task = _tasks.make(task)
        self.task = task
        world = world if world is not None else (task.world if task is not None else None)
        if world is None:
            raise _fathom.InputError("VectorEnv: give a world file or a task")
        self.world = str(world)
        base = list(task.overrides) if task is not None else []
        self.overrides = overrides_list(base) + overrides_list(overrides)
        self.randomize = dict(task.randomize if task is not None else {})
        self.randomize.update(randomize or {})
        action = action or (task.action if task is not None else "wrench")
        dofs = dofs if dofs is not None else (task.dofs if task is not None else None)
        rate = control_rate or (task.control_rate if task is not None else 10.0)
        measured = bool(task.measured) if task is not None else False
        vehicle = task.vehicle if task is not None else ""
        self.num_envs = int(num_envs)
        self._core = _fathom.VecEnv(self.world, self.overrides, self.num_envs, vehicle, action, dofs, float(rate),
                                    int(threads or 0), measured)
        self.control_rate = rate
        self.control_dt = self._core.period * self._core.dt
        if max_episode_steps is None:
            max_episode_steps = int(round(task.episode_seconds / self.control_dt)) if task is not None else 1000
        self.max_episode_steps = int(max_episode_steps)
        self.action_mode = action
        self._raw_actions = self._core.actions          # zero-copy view of the C++ action buffer
        self._raw_obs = self._core.obs                  # zero-copy, read-only view of the C++ states
        self._elapsed = np.zeros(self.num_envs, dtype=np.int64)
        self._seed = 0 if seed is None else int(seed)
        self._rngs = [np.random.default_rng(np.random.SeedSequence([self._seed, i])) for i in range(self.num_envs)]
        self._episode_seed = np.zeros(self.num_envs, dtype=np.uint64)
        self._randomized = [dict() for _ in range(self.num_envs)]
        if task is not None:
            task.bind(self)
            self.single_observation_space = task.observation_space()
            self.single_action_space = task.action_space()
        else:
            n = self._core.action_dim
            self.single_observation_space = _box(-np.inf, np.inf, (12,))
            self.single_action_space = _box(-np.inf, np.inf, (n,))
        so, sa = self.single_observation_space, self.single_action_space
        self.observation_space = _box(np.broadcast_to(so.low, (self.num_envs,) + so.shape),
                                      np.broadcast_to(so.high, (self.num_envs,) + so.shape),
                                      (self.num_envs,) + so.shape)
        self.action_space = _box(np.broadcast_to(sa.low, (self.num_envs,) + sa.shape),
                                 np.broadcast_to(sa.high, (self.num_envs,) + sa.shape),
                                 (self.num_envs,) + sa.shape)
        self._obs = np.zeros((self.num_envs,) + so.shape) if task is not None else None
        self._reward = np.zeros(self.num_envs)
        self._terminated = np.zeros(self.num_envs, dtype=bool)
        self._truncated = np.zeros(self.num_envs, dtype=bool)
        self._done = np.zeros(self.num_envs, dtype=bool)
        self._tmp = np.zeros(self.num_envs, dtype=bool)

    # ---------------------------------------------------------------- internals
    def _reset_envs(self, ids, seeds=None):
        ids = [int(i) for i in ids]
        if not ids:
            return
        ep_seeds, per_env = [], []
        for k, i in enumerate(ids):
            rng = self._rngs[i]
            s = int(seeds[k]) if seeds is not None else int(rng.integers(0, 2**63))
            values = {p: sample_distribution(d, rng) for p, d in self.randomize.items()}
            self._episode_seed[i] = s
            self._randomized[i] = {p: _plain(v) for p, v in values.items()}
            ep_seeds.append(s)
            from . import format_value
            per_env.append([(p, format_value(v)) for p, v in values.items()])
        self._core.reset(ids, ep_seeds, per_env if self.randomize else [])
        self._elapsed[ids] = 0
        if self.task is not None:
            self.task.reset(np.asarray(ids, dtype=np.int64), [self._rngs[i] for i in ids])

    def _observe(self):
        if self.task is None:
            return self._raw_obs
        self.task.observe(self._raw_obs, self._obs)
        return self._obs

    def _info(self, ids=None):
        ids = range(self.num_envs) if ids is None else ids
        return {"seed": self._episode_seed.copy(), "randomized": [self._randomized[i] for i in range(self.num_envs)]}

    # ---------------------------------------------------------------- Gymnasium vector API
    def reset(self, seed=None, options=None):
        """Resets every env. seed: an int (env i gets episode seed seed + i, and its
        random stream for later episodes restarts from (seed, i)) or a list of one
        per env; None draws episode seeds from each env's stream."""
        if seed is not None:
            seeds = list(seed) if hasattr(seed, "__len__") else [int(seed) + i for i in range(self.num_envs)]
            base = seeds[0] if hasattr(seed, "__len__") else int(seed)
            self._rngs = [np.random.default_rng(np.random.SeedSequence([int(base), i])) for i in range(self.num_envs)]
        else:
            seeds = None
        self._reset_envs(range(self.num_envs), seeds)
        return self._observe(), self._info()

    def step(self, actions):
        a = np.asarray(actions, dtype=np.float64)
        n = self.single_action_space.shape[0]
        if n > 0:
            if a.shape != (self.num_envs, n):
                raise _fathom.InputError("VectorEnv.step: actions of shape %s, expected %s" % (a.shape, (self.num_envs, n)))
            if self.task is not None:
                self.task.command(a, self._raw_actions)
            else:
                np.copyto(self._raw_actions, a)
        self._core.step()
        self._elapsed += 1
        failed = self._core.failed
        obs = self._observe()
        # Raw mode reuses its result arrays: a step allocates no numpy buffer.
        terminated, truncated, done = self._terminated, self._truncated, self._done
        np.equal(failed, 1, out=terminated)
        if self.task is not None:
            reward = self.task.reward(self._raw_obs, a)
            terminated |= self.task.terminated(self._raw_obs)
        else:
            reward = self._reward
        np.greater_equal(self._elapsed, self.max_episode_steps, out=truncated)
        truncated |= np.equal(failed, 2, out=self._tmp)
        info = {}
        np.logical_or(terminated, truncated, out=done)
        if done.any():
            ids = np.flatnonzero(done)
            final_obs = [None] * self.num_envs
            final_info = [None] * self.num_envs
            for i in ids:
                final_obs[i] = obs[i].copy()
                final_info[i] = {"seed": int(self._episode_seed[i]), "randomized": self._randomized[i],
                                 "episode_steps": int(self._elapsed[i]), "error": self._core.error(int(i)) or None}
            self._reset_envs(ids)
            obs = self._observe()
            info = {"final_observation": final_obs, "final_info": final_info, "_final_observation": done.copy()}
            info.update(self._info())
        return obs, reward, terminated, truncated, info

    def close(self):
        self._core = None

    # ---------------------------------------------------------------- extras
    @property
    def raw_state(self):
        """The (num_envs, 12) true (or, for tasks that observe measurements, measured) states: a zero-copy view."""
        return self._raw_obs

    @property
    def times(self):
        return self._core.times

    def save_state(self, i):
        """Env i's running state as bytes (World.restore_state reads it: same world and overrides)."""
        return self._core.state_bytes(int(i))

    def __repr__(self):
        return "fathom.VectorEnv(%r, num_envs=%d, task=%s)" % (self.world, self.num_envs,
                                                                 type(self.task).__name__ if self.task else None)
