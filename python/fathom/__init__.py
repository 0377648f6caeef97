"""fathom for Python: worlds stepped from numpy, Python controllers in the loop,
and a batched vector environment (docs/python.md).

    import fathom
    w = fathom.World("worlds/default.world", seed=1, overrides={"vehicle[rov].pose.xyz": "0 0 5"})
    w.step(100)                  # 100 physics steps
    x = w.state("rov")           # (12,) float64: STATE_NAMES order
    w.set_wrench("rov", [20, 0, 0, 0, 0, 0], dofs="u")

Conventions: world NED, body FRD, SI units, radians. A state is
x y z roll pitch yaw u v w p q r (STATE_NAMES), a wrench X Y Z K M N
(WRENCH_NAMES, N and N m).
"""
import os as _os

from . import _fathom
from ._fathom import DivergedError, InputError, PluginError, STATE_NAMES, WRENCH_NAMES
from .controller import Controller
from .log import read_log, read_summary
from .vector import VectorEnv, Box
from . import tasks

__all__ = ["World", "Controller", "VectorEnv", "Box", "read_log", "read_summary", "InputError", "DivergedError", "PluginError",
           "STATE_NAMES", "WRENCH_NAMES", "tasks", "format_value", "overrides_list"]


def format_value(v):
    """A Python value as world-file text: numbers in the shortest form that
    reads back to the same double, sequences space-separated, bools as
    true/false, strings as they are."""
    if isinstance(v, str):
        return v
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return repr(v)
    try:
        import numpy as _np
        if isinstance(v, _np.generic):
            return format_value(v.item())
    except ImportError:  # pragma: no cover
        pass
    try:
        return " ".join(format_value(x) for x in v)
    except TypeError:
        return str(v)


def overrides_list(overrides):
    """{path: value} (or [(path, value)] or ["path=value"]) as [(path, text)],
    the CLI's --set overrides in order."""
    if not overrides:
        return []
    if isinstance(overrides, dict):
        items = overrides.items()
    else:
        items = []
        for o in overrides:
            if isinstance(o, str):
                if "=" not in o or o.startswith("="):
                    raise InputError("--set " + o + ": expected path=value, e.g. physics.duration=60")
                k, v = o.split("=", 1)
                items.append((k, v))
            else:
                items.append(tuple(o))
    return [(str(k), format_value(v)) for k, v in items]


class World:
    """One running world. `World(path, seed=None, overrides=None, duration=None,
    controllers=())`: seed replaces <world seed>, overrides are --set paths to
    values, duration replaces <physics duration> (s). Load errors raise
    InputError with the CLI's file:line message.

    Controllers: objects with `compute(state, ref, t, dt) -> 6 wrench values`
    and attributes `dofs` (e.g. "u yaw"), optional `rate` (Hz, default every
    physics step), `vehicle` (default the first) and `reset()`. They run in the
    controllers phase of each step they are due, reading the measured state
    and the references the world's sensors and guidance wrote for that step;
    their DOFs of `tau` are theirs (over any controller plugin's)."""

    def __init__(self, path, seed=None, overrides=None, duration=None, controllers=(), _core=None):
        if _core is not None:
            self._w = _core
        else:
            self._w = _fathom.World(_os.fspath(path), seed, overrides_list(overrides), duration)
        self.controllers = []
        for c in controllers:
            self.add_controller(c)

    # --- running
    def step(self, n=1):
        """Advance n physics steps (fewer at the world's end). False once the world is done."""
        return self._w.step(int(n))

    def run(self, duration=None):
        """Advance `duration` simulated seconds, or to the world's end when None. Returns the steps taken."""
        return self._w.run(duration)

    def reset(self, seed=None):
        """Back to t = 0 with `seed` (default: this world's current seed); Python controllers' reset() is called."""
        self._w.reset(seed)

    def clone(self):
        """An independent copy of this running state (Python controllers deep-copied)."""
        c = World(None, _core=self._w.clone())
        c.controllers = list(self.controllers)
        return c

    def save_state(self):
        """The whole running state as bytes (for restore_state on a world of the same model)."""
        return self._w.save_state()

    def restore_state(self, state):
        self._w.restore_state(bytes(state))

    # --- reading
    def state(self, vehicle=0):
        """True state now (at w.time): float64 (12,) x y z roll pitch yaw u v w p q r."""
        return self._w.state(vehicle)

    def measured_state(self, vehicle=0):
        """The measured state the controllers read in the last step ("state_meas")."""
        return self._w.signal(vehicle, "state_meas")

    def signal(self, vehicle, name):
        """Any bus signal of a vehicle by name, as a float64 copy ("tau", "wrench", "thruster_rpm", ...)."""
        return self._w.signal(vehicle, name)

    # --- commanding
    def set_wrench(self, vehicle, tau, dofs=None):
        """Ideal controller: hold `tau` (6 values X Y Z K M N) on the DOFs `dofs`
        (None = all six; "u yaw", ["X", "N"], [0, 5]) from the next step on."""
        self._w.set_wrench(vehicle, tau, dofs)

    def set_thrust(self, vehicle, commands):
        """Hold one command per thruster in "thruster_cmd" (units of the thrusters plugin's `command`),
        over any allocator's."""
        self._w.set_thrust(vehicle, commands)

    def release(self, vehicle):
        """Give the DOFs and thrusters set_wrench / set_thrust claimed back to the world's plugins."""
        self._w.release(vehicle)

    def add_controller(self, controller, vehicle=None, dofs=None, rate=None):
        vehicle = getattr(controller, "vehicle", 0) if vehicle is None else vehicle
        dofs = getattr(controller, "dofs", None) if dofs is None else dofs
        rate = getattr(controller, "rate", 0.0) if rate is None else rate
        if not hasattr(controller, "compute"):
            raise InputError("controller %r has no compute(state, ref, t, dt) method" % (controller,))
        self._w.add_controller(controller, vehicle, dofs, float(rate or 0.0))
        self.controllers.append(controller)

    # --- logs
    def open_logs(self, run_dir):
        """Write <vehicle>.csv files into run_dir (created) from now on, as `fathom run` does."""
        _os.makedirs(run_dir, exist_ok=True)
        self._w.open_logs(_os.fspath(run_dir))

    def flush_logs(self):
        self._w.flush_logs()

    def log_columns(self, vehicle=0):
        return self._w.log_columns(vehicle)

    def summary(self):
        """What summary.json says about the run so far: world, seed, time, steps, final states, metrics."""
        metrics = self._w.metrics
        return {
            "world_file": self.path, "world": self.name, "seed": self.seed, "physics_step": self.dt,
            "simulated_seconds": self.time, "physics_steps": self.step_count,
            "vehicles": {v: {"final_state": dict(zip(STATE_NAMES, self.state(v).tolist())),
                             "metrics": metrics.get(v, {})} for v in self.vehicles},
            "world_metrics": metrics.get("world", {}),
        }

    metrics = property(lambda self: self._w.metrics, doc="vehicle (or 'world') -> plugin -> name -> value")
    time = property(lambda self: self._w.time, doc="simulated time, s")
    step_count = property(lambda self: self._w.step_count)
    total_steps = property(lambda self: self._w.total_steps)
    dt = property(lambda self: self._w.dt, doc="physics step, s")
    duration = property(lambda self: self._w.duration)
    seed = property(lambda self: self._w.seed)
    name = property(lambda self: self._w.name)
    path = property(lambda self: self._w.path)
    vehicles = property(lambda self: self._w.vehicles)
    done = property(lambda self: self._w.done)

    def __repr__(self):
        return "fathom.World(%r, seed=%d, t=%.6g s)" % (self.path, self.seed, self.time)
