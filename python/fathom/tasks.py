"""Tasks for fathom.VectorEnv: what a step observes, rewards and ends on.

Every task is vectorized over the N envs (numpy, no Python loop per env) and
says, as class attributes, its world, action ("wrench" on `dofs` or "thrust"),
control rate, episode length and default domain randomization.

| task | world | observation | action | reward | terminated |
|---|---|---|---|---|---|
| station_keeping | worlds/python/station_keeping.world: current (speed U(0, 0.3) m/s, direction U(-pi, pi)) and sensor noise randomized per episode | 13: position error to the target (NED, m), sin and cos of the yaw error, roll, pitch, body velocities u v w p q r (measured) | 4 in [-1, 1]: body wrench X Y Z N, scaled by 80 80 80 20 N / N m | exp(-(|e_p|^2 + 0.5 e_yaw^2 + 0.1 |nu|^2)) - 0.01 |a|^2 | |e_p| > 5 m or |roll|, |pitch| > 1 rad |
| velocity_tracking | worlds/python/velocity_tracking.world | 14: u v w r, their commands, their errors, roll, pitch (measured) | 4 in [-1, 1]: X Y Z N, scaled by 80 80 80 20 | exp(-4 |nu_c - nu|^2 (u v w r)) - 0.1 (roll^2 + pitch^2) - 0.01 |a|^2 | |roll|, |pitch| > 1 rad |
| path_following | worlds/python/velocity_tracking.world | 8: signed cross-track error, sin and cos of the heading error to the path tangent, depth error, u v w r (measured) | 4 in [-1, 1]: X Y Z N | along-track speed - 2 cte^2 - 0.5 e_z^2 - 0.01 |a|^2 (per second) | cte > 5 m |

Rewards are per control step; the first two are at most 1 (a positive reward for
staying alive, so termination is never a way out). Commands: velocity_tracking samples u U(-0.5, 0.5), v, w U(-0.3, 0.3) m/s, r U(-0.3, 0.3) rad/s
per episode; path_following a circle (radius 3 m) or a lawnmower (3 legs of 8 m, 3 m apart),
chosen per episode, starting at the vehicle's start point.

A task of your own: subclass Task; bind(env) gets the env, reset(ids, rngs)
the envs starting an episode, observe(raw, out), reward(raw, actions),
terminated(raw) take the (N, 12) state buffer (true or measured, per `measured`).
"""
import numpy as np

from . import _fathom

def _world(name):
    import os
    here = os.path.dirname(os.path.abspath(__file__))
    # the source tree (FATHOM_SOURCE_DIR, or the build tree's parent), then the
    # install prefix's share/fathom (<prefix>/lib/python3.X/dist-packages/fathom)
    for root in (os.environ.get("FATHOM_SOURCE_DIR"), os.path.join(here, "..", "..", ".."),
                 os.path.join(here, "..", ".."), os.path.join(here, "..", "..", "..", "..", "share", "fathom")):
        if root:
            p = os.path.join(root, "worlds", "python", name)
            if os.path.exists(p):
                return os.path.abspath(p)
    return os.path.join("worlds", "python", name)


def _wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


class Task:
    world = None
    overrides = ()
    randomize = {}
    vehicle = ""
    action = "wrench"
    dofs = "X Y Z N"
    control_rate = 10.0
    episode_seconds = 30.0
    measured = True
    obs_dim = 12
    # wrench: scale per claimed DOF (actions in [-1, 1]); thrust: one scale for all
    scale = np.array([80.0, 80.0, 80.0, 20.0])

    def bind(self, env):
        self.n = env.num_envs
        self.dt = env.control_dt
        dof_index = [i for i in range(6) if _dof_mask(self.dofs)[i]]
        self._dof_index = np.array(dof_index)
        self.action_dim = len(dof_index) if self.action == "wrench" else env._core.action_dim
        self._scaled = np.zeros((self.n, self.action_dim))

    def observation_space(self):
        from .vector import _box
        return _box(-np.inf, np.inf, (self.obs_dim,))

    def action_space(self):
        from .vector import _box
        return _box(-1.0, 1.0, (self.action_dim,))

    def command(self, a, out):
        """Actions in [-1, 1] -> the raw command buffer (N, 6 or n_thrusters), in place."""
        np.clip(a, -1.0, 1.0, out=self._scaled)
        self._scaled *= self.scale
        if self.action == "wrench":
            out[:, self._dof_index] = self._scaled
        else:
            out[:] = self._scaled

    def reset(self, ids, rngs):
        pass

    def observe(self, raw, out):
        out[:] = raw

    def reward(self, raw, a):
        return np.zeros(raw.shape[0])

    def terminated(self, raw):
        return np.zeros(raw.shape[0], dtype=bool)

    # the raw action dimension the env must take (wrench mode: 6, on `dofs`)


def _dof_mask(dofs):
    words = {"x": 0, "u": 0, "surge": 0, "X": 0, "y": 1, "v": 1, "sway": 1, "Y": 1, "z": 2, "w": 2, "heave": 2,
             "depth": 2, "Z": 2, "roll": 3, "p": 3, "K": 3, "pitch": 4, "q": 4, "M": 4, "yaw": 5, "r": 5,
             "heading": 5, "N": 5}
    if dofs is None:
        return [True] * 6
    items = dofs.replace(",", " ").split() if isinstance(dofs, str) else list(dofs)
    mask = [False] * 6
    for d in items:
        if d == "all":
            return [True] * 6
        k = words.get(d, d) if isinstance(d, str) else int(d)
        if not isinstance(k, int):
            raise _fathom.InputError("unknown DOF %r" % (d,))
        mask[k] = True
    return mask


class StationKeeping(Task):
    world = property(lambda self: _world("station_keeping.world"))
    randomize = {"plugin[water_current].speed": ("uniform", 0.0, 0.3),
                 "plugin[water_current].direction": ("uniform", -np.pi, np.pi)}
    obs_dim = 13
    episode_seconds = 30.0

    def bind(self, env):
        super().bind(env)
        self.target = np.tile(np.array([0.0, 0.0, 2.0, 0.0]), (self.n, 1))

    def _errors(self, raw):
        e_p = raw[:, 0:3] - self.target[:, 0:3]
        e_yaw = _wrap(raw[:, 5] - self.target[:, 3])
        return e_p, e_yaw

    def observe(self, raw, out):
        e_p, e_yaw = self._errors(raw)
        out[:, 0:3] = e_p
        out[:, 3] = np.sin(e_yaw)
        out[:, 4] = np.cos(e_yaw)
        out[:, 5:7] = raw[:, 3:5]
        out[:, 7:13] = raw[:, 6:12]

    def reward(self, raw, a):
        e_p, e_yaw = self._errors(raw)
        return np.exp(-(np.sum(e_p**2, 1) + 0.5 * e_yaw**2 + 0.1 * np.sum(raw[:, 6:12]**2, 1))) - 0.01 * np.sum(a**2, 1)

    def terminated(self, raw):
        e_p, _ = self._errors(raw)
        return (np.sum(e_p**2, 1) > 25.0) | (np.abs(raw[:, 3]) > 1.0) | (np.abs(raw[:, 4]) > 1.0)


class VelocityTracking(Task):
    world = property(lambda self: _world("velocity_tracking.world"))
    obs_dim = 14
    episode_seconds = 20.0
    low = np.array([-0.5, -0.3, -0.3, -0.3])
    high = np.array([0.5, 0.3, 0.3, 0.3])

    def bind(self, env):
        super().bind(env)
        self.cmd = np.zeros((self.n, 4))

    def reset(self, ids, rngs):
        for i, rng in zip(ids, rngs):
            self.cmd[i] = rng.uniform(self.low, self.high)

    def _vel(self, raw):
        return raw[:, [6, 7, 8, 11]]

    def observe(self, raw, out):
        v = self._vel(raw)
        out[:, 0:4] = v
        out[:, 4:8] = self.cmd
        out[:, 8:12] = self.cmd - v
        out[:, 12:14] = raw[:, 3:5]

    def reward(self, raw, a):
        e = self.cmd - self._vel(raw)
        return np.exp(-4.0 * np.sum(e**2, 1)) - 0.1 * np.sum(raw[:, 3:5]**2, 1) - 0.01 * np.sum(a**2, 1)

    def terminated(self, raw):
        return (np.abs(raw[:, 3]) > 1.0) | (np.abs(raw[:, 4]) > 1.0)


def circle_path(radius=3.0, n=96, start=(0.0, 0.0)):
    """A circle through `start`, heading north there, as (n+1, 2) NED waypoints."""
    th = np.linspace(0, 2 * np.pi, n + 1)
    return np.stack([start[0] + radius * np.sin(th), start[1] + radius * (1 - np.cos(th))], 1)


def lawnmower_path(legs=3, length=8.0, spacing=3.0, start=(0.0, 0.0)):
    pts = []
    for k in range(legs):
        y = start[1] + k * spacing
        xs = (start[0], start[0] + length) if k % 2 == 0 else (start[0] + length, start[0])
        pts += [(xs[0], y), (xs[1], y)]
    return np.array(pts)


class PathFollowing(Task):
    world = property(lambda self: _world("velocity_tracking.world"))
    obs_dim = 8
    episode_seconds = 60.0
    depth = 2.0

    def bind(self, env):
        super().bind(env)
        self.paths = [circle_path(), lawnmower_path()]
        self.which = np.zeros(self.n, dtype=np.int64)

    def reset(self, ids, rngs):
        for i, rng in zip(ids, rngs):
            self.which[i] = int(rng.integers(len(self.paths)))

    def _geometry(self, raw):
        """Signed cross-track error, path tangent angle, along-track speed."""
        n = raw.shape[0]
        cte = np.zeros(n)
        tangent = np.zeros(n)
        for k, path in enumerate(self.paths):
            m = self.which == k
            if not m.any():
                continue
            p = raw[m][:, 0:2]
            a, b = path[:-1], path[1:]
            d = b - a
            L2 = np.sum(d**2, 1)
            s = np.clip(np.einsum("nsk,sk->ns", p[:, None, :] - a[None], d) / L2, 0, 1)
            closest = a[None] + s[..., None] * d[None]
            dist2 = np.sum((p[:, None, :] - closest)**2, 2)
            j = np.argmin(dist2, 1)
            dj = d[j]
            rel = p - a[j]
            cross = dj[:, 0] * rel[:, 1] - dj[:, 1] * rel[:, 0]
            cte[m] = np.sign(cross) * np.sqrt(dist2[np.arange(len(j)), j])
            tangent[m] = np.arctan2(dj[:, 1], dj[:, 0])
        return cte, tangent

    def observe(self, raw, out):
        cte, tangent = self._geometry(raw)
        e_psi = _wrap(raw[:, 5] - tangent)
        out[:, 0] = cte
        out[:, 1] = np.sin(e_psi)
        out[:, 2] = np.cos(e_psi)
        out[:, 3] = raw[:, 2] - self.depth
        out[:, 4:8] = raw[:, [6, 7, 8, 11]]

    def reward(self, raw, a):
        cte, tangent = self._geometry(raw)
        psi = raw[:, 5]
        # NED velocity along the tangent (u, v rotated by yaw)
        vn = np.cos(psi) * raw[:, 6] - np.sin(psi) * raw[:, 7]
        ve = np.sin(psi) * raw[:, 6] + np.cos(psi) * raw[:, 7]
        along = vn * np.cos(tangent) + ve * np.sin(tangent)
        return (along - 2.0 * cte**2 - 0.5 * (raw[:, 2] - self.depth)**2 - 0.01 * np.sum(a**2, 1)) * self.dt

    def terminated(self, raw):
        cte, _ = self._geometry(raw)
        return np.abs(cte) > 5.0


TASKS = {"station_keeping": StationKeeping, "velocity_tracking": VelocityTracking, "path_following": PathFollowing}


def make(name, **kwargs):
    if name not in TASKS:
        raise _fathom.InputError("unknown task %r (tasks: %s)" % (name, ", ".join(sorted(TASKS))))
    return TASKS[name](**kwargs)
