"""The `python` controller plugin (<plugin file="python" module=... class=...>):
the same class as a world-file plugin and as a fathom.World controller gives
the same trajectory bit for bit; Python exceptions stop the run with their
traceback (PluginError here, exit code 4 in the CLI)."""
import os
import re
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import fathom

ROOT = os.environ.get("FATHOM_SOURCE_DIR") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
WORLD = os.path.join(ROOT, "worlds", "python", "heading_python.world")
sys.path.insert(0, os.path.join(ROOT, "examples", "python"))
import heading  # noqa: E402


def variant(text, name):
    # keep the world's relative paths valid: write next to the original
    p = os.path.join(os.path.dirname(WORLD), ".test_%s_%d.world" % (name, os.getpid()))
    with open(p, "w") as f:
        f.write(text)
    return p


class PythonPlugin(unittest.TestCase):
    def setUp(self):
        with open(WORLD) as f:
            self.text = f.read()
        self.made = []

    def tearDown(self):
        for p in self.made:
            os.remove(p)

    def world(self, text, name):
        p = variant(text, name)
        self.made.append(p)
        return p

    def test_plugin_equals_python_controller(self):
        a = fathom.World(WORLD)
        without = re.sub(r'<plugin file="python".*?/>', "", self.text, flags=re.S)
        b = fathom.World(self.world(without, "bare"), controllers=[heading.Heading(yaw=1.0, u=0.3)])
        for _ in range(30):
            a.step(100)
            b.step(100)
            self.assertEqual(a.state().tobytes(), b.state().tobytes())
        self.assertAlmostEqual(a.state()[5], 1.0, delta=0.01)

    def test_reset_and_clone(self):
        w = fathom.World(WORLD)
        w.run(1.0)
        c = w.clone()
        x = w.state()
        w.reset()
        w.run(1.0)
        self.assertEqual(w.state().tobytes(), x.tobytes())
        c.run(0.5)
        self.assertGreater(c.time, w.time)

    def test_object_state_survives_clone_restore_and_reset(self):
        # A controller with history (an integral) as a world-file plugin: its
        # attributes are pickled into the saved state.
        module = os.path.relpath(os.path.join(ROOT, "python", "tests", "stateful_controller.py"),
                                 os.path.dirname(WORLD))
        text = re.sub(r'<plugin file="python".*?/>',
                      '<plugin file="python" module="%s" class="SurgePI" rate="10" dofs="u"/>' % module,
                      self.text, flags=re.S)
        path = self.world(text, "stateful")
        w = fathom.World(path)
        w.step(1234)
        saved = w.save_state()
        c = w.clone()
        tail = [w.step(100) and w.state().tobytes() for _ in range(9)]
        self.assertEqual([c.step(100) and c.state().tobytes() for _ in range(9)], tail)
        fresh = fathom.World(path)
        fresh.restore_state(saved)
        self.assertEqual([fresh.step(100) and fresh.state().tobytes() for _ in range(9)], tail)
        # Reset: the attributes as the constructor left them (a rerun is bit for bit the first run).
        first = fathom.World(path)
        first.step(1234)
        x = first.state().tobytes()
        w.reset()
        w.step(1234)
        self.assertEqual(w.state().tobytes(), x)

    def test_exception_is_a_plugin_error_with_the_traceback(self):
        p = self.world(self.text.replace('class="Heading"', 'class="Faulty"'), "faulty")
        w = fathom.World(p)
        with self.assertRaises(fathom.PluginError) as cm:
            w.run()
        msg = str(cm.exception)
        self.assertIn("Traceback (most recent call last)", msg)
        self.assertIn("heading.py", msg)
        self.assertIn("RuntimeError: sensor fault at t=1.0", msg)

    def test_bad_class_is_a_load_error(self):
        p = self.world(self.text.replace('class="Heading"', 'class="NoSuchClass"'), "noclass")
        with self.assertRaises(fathom.InputError) as cm:
            fathom.World(p)
        self.assertIn("NoSuchClass", str(cm.exception))

    def test_in_a_vector_env_on_threads(self):
        env = fathom.VectorEnv(WORLD, num_envs=4, action="none", threads=2, max_episode_steps=10**6)
        env.reset(seed=3)
        for _ in range(20):
            obs, *_ = env.step(np.zeros((4, 0)))
        w = fathom.World(WORLD, seed=3)
        w.run(2.0)
        for i in range(4):
            self.assertEqual(obs[i].tobytes(), w.state().tobytes())

    def test_cli_exit_code_4(self):
        exe = os.environ.get("FATHOM_EXE", "")
        if not os.path.exists(exe):
            self.skipTest("the fathom CLI is not built")
        p = self.world(self.text.replace('class="Heading"', 'class="Faulty"'), "cli")
        out = tempfile.mkdtemp()
        r = subprocess.run([exe, "run", p, "--out", out, "--force", "--quiet"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 4, r.stderr)
        self.assertIn("RuntimeError: sensor fault at t=1.0", r.stderr)
        ok = subprocess.run([exe, "run", WORLD, "--out", out, "--force", "--quiet"], capture_output=True, text=True)
        self.assertEqual(ok.returncode, 0, ok.stderr)
        cols = fathom.read_log(out, "rov", pandas=False)
        self.assertAlmostEqual(cols["yaw"][-1], 1.0, delta=0.01)


if __name__ == "__main__":
    unittest.main()
