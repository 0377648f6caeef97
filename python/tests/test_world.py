"""fathom.World: loading and its errors, state and signals, determinism across
reset / clone / save-restore, the ideal controller (set_wrench / set_thrust),
Python controllers, and logs (run by ctest: python_module)."""
import os
import sys
import tempfile
import unittest

import numpy as np

import fathom

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from stateful_controller import SurgePI  # noqa: E402

ROOT = os.environ.get("FATHOM_SOURCE_DIR") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DEFAULT = os.path.join(ROOT, "worlds", "default.world")
THRUST = os.path.join(ROOT, "worlds", "python", "rov_thrusters.world")
NOISY = os.path.join(ROOT, "worlds", "python", "velocity_tracking.world")


def trajectory(w, steps, vehicle="rov"):
    rows = []
    for _ in range(steps):
        w.step()
        rows.append(np.concatenate([w.state(vehicle), w.measured_state(vehicle), w.signal(vehicle, "tau")]))
    return np.array(rows)


def same_bits(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


class LoadErrors(unittest.TestCase):
    def write(self, text):
        d = tempfile.mkdtemp()
        p = os.path.join(d, "bad.world")
        with open(p, "w") as f:
            f.write(text)
        return p

    def test_bad_attribute_names_file_and_line(self):
        p = self.write('<?xml version="1.0"?>\n<world name="w">\n  <physics step="-1" duration="1"/>\n</world>\n')
        with self.assertRaises(fathom.InputError) as cm:
            fathom.World(p)
        self.assertTrue(str(cm.exception).startswith(p + ":3: "), str(cm.exception))
        self.assertIsInstance(cm.exception, ValueError)

    def test_malformed_xml(self):
        p = self.write('<world name="w">\n<physics step="0.001"\n</world>\n')
        with self.assertRaises(fathom.InputError) as cm:
            fathom.World(p)
        self.assertRegex(str(cm.exception), "^" + p + r":\d+: ")

    def test_override_error_is_the_clis(self):
        with self.assertRaises(fathom.InputError) as cm:
            fathom.World(DEFAULT, overrides={"physics.step": -1})
        self.assertRegex(str(cm.exception), r"default\.world:\d+: <physics step>: expected a value > 0")
        with self.assertRaises(fathom.InputError) as cm:
            fathom.World(DEFAULT, overrides={"vehicle[nope].pose.xyz": "0 0 1"})
        self.assertIn("nope", str(cm.exception))

    def test_same_message_as_the_cli(self):
        import subprocess
        exe = os.environ.get("FATHOM_EXE", "")
        if not os.path.exists(exe):
            self.skipTest("the fathom CLI is not built")
        p = self.write('<?xml version="1.0"?>\n<world name="w">\n  <physics step="0.001" duration="1"/>\n'
                       '  <vehicle name="rov" model="nowhere.urdf"/>\n</world>\n')
        with self.assertRaises(fathom.InputError) as cm:
            fathom.World(p, overrides={"physics.duration": "2"})
        r = subprocess.run([exe, "run", p, "--set", "physics.duration=2", "--out", tempfile.mkdtemp() + "/o"],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn(str(cm.exception), r.stderr)
        self.assertTrue(str(cm.exception).startswith(p + ":4: "), str(cm.exception))

    def test_missing_file(self):
        with self.assertRaises(fathom.InputError):
            fathom.World(os.path.join(ROOT, "worlds", "no_such.world"))

    def test_unknown_vehicle_and_signal(self):
        w = fathom.World(DEFAULT)
        with self.assertRaises(KeyError):
            w.state("auv")
        with self.assertRaises(KeyError):
            w.signal("rov", "no_such_signal")


class StateAndSignals(unittest.TestCase):
    def test_shapes_dtypes_and_overrides(self):
        w = fathom.World(DEFAULT, seed=3, overrides={"vehicle[rov].pose.xyz": [1, 2, 5]}, duration=2)
        self.assertEqual(w.seed, 3)
        self.assertEqual(w.duration, 2)
        self.assertEqual(w.vehicles, ["rov"])
        s = w.state("rov")
        self.assertEqual(s.shape, (12,))
        self.assertEqual(s.dtype, np.float64)
        np.testing.assert_allclose(s[:3], [1, 2, 5], atol=1e-12)
        self.assertEqual(w.signal("rov", "tau").shape, (6,))
        self.assertEqual(w.signal("rov", "added_mass").shape, (36,))
        self.assertEqual(fathom.STATE_NAMES, ("x", "y", "z", "roll", "pitch", "yaw", "u", "v", "w", "p", "q", "r"))
        self.assertEqual(fathom.WRENCH_NAMES, ("X", "Y", "Z", "K", "M", "N"))

    def test_time_step_and_run(self):
        w = fathom.World(DEFAULT, duration=1)
        self.assertEqual(w.time, 0.0)
        self.assertTrue(w.step(10))
        self.assertAlmostEqual(w.time, 10 * w.dt)
        self.assertEqual(w.run(0.5), 500)
        w.run()
        self.assertTrue(w.done)
        self.assertFalse(w.step())
        # surge wrench 20 N from t = 0: the vehicle moves forward
        self.assertGreater(w.state("rov")[6], 0.01)

    def test_state_is_now_not_the_start_of_the_last_step(self):
        w = fathom.World(DEFAULT)
        w.step(200)
        before = w.state()
        w.step()
        # the bus "state" is the state at the start of the step just taken
        self.assertTrue(same_bits(w.signal("rov", "state"), before))


class Determinism(unittest.TestCase):
    def test_same_seed_same_trajectory(self):
        a = trajectory(fathom.World(NOISY, seed=5), 300)
        b = trajectory(fathom.World(NOISY, seed=5), 300)
        c = trajectory(fathom.World(NOISY, seed=6), 300)
        self.assertTrue(same_bits(a, b))
        self.assertFalse(same_bits(a, c))  # the sensor noise follows the seed

    def test_reset(self):
        w = fathom.World(NOISY, seed=5)
        a = trajectory(w, 300)
        w.reset()
        self.assertEqual(w.time, 0.0)
        self.assertTrue(same_bits(trajectory(w, 300), a))
        w.reset(seed=6)
        c = trajectory(w, 300)
        self.assertTrue(same_bits(c, trajectory(fathom.World(NOISY, seed=6), 300)))

    def test_clone_and_save_restore(self):
        w = fathom.World(NOISY, seed=2)
        w.set_wrench("rov", [30, 0, 5, 0, 0, 2])
        w.step(250)
        c = w.clone()
        saved = w.save_state()
        self.assertIsInstance(saved, bytes)
        a = trajectory(w, 300)
        self.assertTrue(same_bits(trajectory(c, 300), a))  # the clone keeps the commands too
        w.restore_state(saved)
        self.assertAlmostEqual(w.time, 250 * w.dt)
        self.assertTrue(same_bits(trajectory(w, 300), a))
        with self.assertRaises(fathom.InputError):
            w.restore_state(b"not a state")
        with self.assertRaises(fathom.InputError):
            fathom.World(DEFAULT).restore_state(saved)  # another world


class IdealController(unittest.TestCase):
    def test_set_wrench_owns_the_claimed_dofs(self):
        w = fathom.World(DEFAULT)
        w.set_wrench("rov", [10, 0, 0, 0, 0, 0], dofs="u")
        w.step(3)
        tau = w.signal("rov", "tau")
        self.assertEqual(tau[0], 10.0)  # over scripted_wrench's 20 N
        w.release("rov")
        w.step(20)  # scripted_wrench runs at 100 Hz
        self.assertEqual(w.signal("rov", "tau")[0], 20.0)
        with self.assertRaises(fathom.InputError):
            w.set_wrench("rov", [1, 2, 3])
        with self.assertRaises(fathom.InputError):
            w.set_wrench("rov", [1] * 6, dofs="surge bogus")

    def test_set_wrench_without_actuators_is_the_wrench(self):
        w = fathom.World(DEFAULT)
        w.set_wrench("rov", [0, 0, 0, 0, 0, 3.0])
        w.step(2)
        self.assertTrue(same_bits(w.signal("rov", "tau"), np.array([0, 0, 0, 0, 0, 3.0])))
        w.run(2.0)
        self.assertGreater(w.state()[11], 0.05)  # yaw rate from N = 3 N m
        self.assertLess(abs(w.state()[6]), 1e-6)  # no surge: scripted_wrench's 20 N is overridden

    def test_set_thrust(self):
        w = fathom.World(THRUST)
        f = np.array([10, 10, -10, -10, 0, 0, 0, 0], dtype=float)
        w.set_thrust("rov", f)
        w.step(2)
        self.assertTrue(same_bits(w.signal("rov", "thruster_cmd"), f))
        w.step(3000)
        self.assertGreater(np.abs(w.state()[6:12]).max(), 0.01)
        with self.assertRaises(fathom.InputError):
            w.set_thrust("rov", [1, 2])
        with self.assertRaises(fathom.InputError):
            fathom.World(DEFAULT).set_thrust("rov", np.zeros(8))


class SurgeP:
    dofs = "u"
    rate = 20.0

    def __init__(self, target=0.4, kp=400.0):
        self.target, self.kp, self.calls, self.resets = target, kp, 0, 0

    def compute(self, state, ref, t, dt):
        self.calls += 1
        assert state.shape == (12,) and ref.shape == (12,) and abs(dt - 0.05) < 1e-12
        return [self.kp * (self.target - state[6]), 0, 0, 0, 0, 0]

    def reset(self):
        self.resets += 1


class Boom:
    dofs = "yaw"

    def compute(self, state, ref, t, dt):
        if t > 0.01:
            raise ZeroDivisionError("boom at t=%g" % t)
        return np.zeros(6)


class PythonControllers(unittest.TestCase):
    def test_controller_in_the_loop(self):
        c = SurgeP()
        w = fathom.World(DEFAULT, controllers=[c], duration=10)
        w.run(8.0)
        self.assertEqual(c.calls, 8 * 20)
        self.assertAlmostEqual(w.state()[6], 0.4, delta=0.03)
        w.reset()
        self.assertEqual(c.resets, 1)

    def test_controller_determinism_with_clone(self):
        w = fathom.World(NOISY, seed=4, controllers=[SurgeP()])
        w.step(500)
        c = w.clone()
        self.assertTrue(same_bits(trajectory(w, 400), trajectory(c, 400)))

    def test_exception_stops_the_step_with_its_traceback(self):
        import traceback
        w = fathom.World(DEFAULT, controllers=[Boom()])
        try:
            w.run(1.0)
            self.fail("no exception")
        except ZeroDivisionError as e:
            text = "".join(traceback.format_exception(e))
        self.assertIn("boom at t=0.011", text)
        self.assertIn("in compute", text)  # the Python frame that raised
        self.assertLess(w.time, 0.02)


class PythonControllerState(unittest.TestCase):
    """save_state carries each Python controller's attributes and the wrench it holds between updates."""

    def test_restore_mid_period_into_a_fresh_world(self):
        a = fathom.World(NOISY, seed=3, controllers=[SurgePI()])
        a.step(1234)  # 1.234 s: mid-way through a 10 Hz controller period
        saved = a.save_state()
        calls = a.controllers[0].calls
        tail = trajectory(a, 900)
        b = fathom.World(NOISY, seed=3, controllers=[SurgePI()])
        b.restore_state(saved)
        self.assertEqual(b.controllers[0].calls, calls)
        self.assertTrue(same_bits(trajectory(b, 900), tail))
        # Into itself, after it ran on.
        a.restore_state(saved)
        self.assertTrue(same_bits(trajectory(a, 900), tail))

    def test_a_restore_that_lost_the_attributes_would_differ(self):
        # The test above can fail: a fresh controller from the saved time on gives another trajectory.
        a = fathom.World(NOISY, seed=3, controllers=[SurgePI()])
        a.step(1234)
        saved = a.save_state()
        tail = trajectory(a, 900)
        b = fathom.World(NOISY, seed=3)
        b.restore_state(saved[16:16 + int.from_bytes(saved[8:16], "little")])  # the engine's bytes alone
        b.add_controller(SurgePI())
        self.assertFalse(same_bits(trajectory(b, 900), tail))

    def test_mismatched_states_are_refused(self):
        plain = fathom.World(NOISY, seed=3)
        plain.step(10)
        with_c = fathom.World(NOISY, seed=3, controllers=[SurgePI()])
        with self.assertRaises(fathom.InputError) as cm:
            with_c.restore_state(plain.save_state())
        self.assertIn("no Python controller state", str(cm.exception))
        two = fathom.World(NOISY, seed=3, controllers=[SurgePI()])
        two.add_controller(SurgeP(), dofs="v")
        with self.assertRaises(fathom.InputError) as cm:
            with_c.restore_state(two.save_state())
        self.assertIn("saved with 2 Python controller(s), this world has 1", str(cm.exception))

    def test_unpicklable_attribute_is_a_clear_error(self):
        c = SurgePI()
        c.handle = lambda x: x
        w = fathom.World(NOISY, controllers=[c])
        with self.assertRaises(fathom.InputError) as cm:
            w.save_state()
        self.assertIn("cannot be pickled", str(cm.exception))


class DepthPd(fathom.Controller):
    dofs = "z"
    rate = 50.0
    parameters = {"z_ref": (3.0, "m", "depth set-point"), "kp": (80.0, "N/m", "gain"), "kd": (60.0, "N s/m", "damping"),
                  "steps": (0, "", "an int"), "on": (True, "", "a bool")}

    def compute(self, state, ref, t, dt):
        return [0, 0, self.kp * (self.z_ref - state[2]) - self.kd * state[8], 0, 0, 0] if self.on else [0] * 6


class DeclaredParameters(unittest.TestCase):
    def test_defaults_conversion_and_errors(self):
        c = DepthPd(kp="100", steps="3", on="false")
        self.assertEqual((c.kp, c.kd, c.steps, c.on), (100.0, 60.0, 3, False))
        with self.assertRaises(fathom.InputError) as cm:
            DepthPd(kq=1)
        self.assertIn("unknown parameter 'kq' (did you mean 'kp'?)", str(cm.exception))
        with self.assertRaises(fathom.InputError):
            DepthPd(kp="fast")
        with self.assertRaises(fathom.InputError):
            DepthPd(steps=1.5)
        self.assertIn("z_ref", DepthPd.describe())

    def test_in_the_loop(self):
        w = fathom.World(DEFAULT, controllers=[DepthPd(z_ref=2.5)], duration=30)
        w.run(25.0)
        self.assertAlmostEqual(w.state()[2], 2.5, delta=0.05)


class Logs(unittest.TestCase):
    def test_read_log(self):
        d = tempfile.mkdtemp()
        w = fathom.World(DEFAULT, duration=1)
        w.open_logs(d)
        w.run()
        w.flush_logs()
        cols = fathom.read_log(d, "rov", pandas=False)
        self.assertEqual(list(cols)[:13], ["t"] + list(fathom.STATE_NAMES))
        self.assertEqual(cols["t"].dtype, np.float64)
        self.assertEqual(len(cols["t"]), 21)  # 20 Hz over 1 s, both ends
        self.assertEqual(cols["t"][-1], 1.0)
        run = fathom.read_log(d, pandas=False)
        self.assertIn("rov", run)
        try:
            import pandas  # noqa: F401
        except ImportError:
            return
        df = fathom.read_log(d, "rov")
        self.assertEqual(list(df.columns), list(cols))
        self.assertTrue((df["x"].to_numpy() == cols["x"]).all())
        s = w.summary()
        self.assertEqual(s["physics_steps"], w.step_count)
        self.assertEqual(set(s["vehicles"]["rov"]["final_state"]), set(fathom.STATE_NAMES))


if __name__ == "__main__":
    unittest.main()
