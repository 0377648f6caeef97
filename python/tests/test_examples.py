"""The Python examples run (tiny sizes: a smoke test, not their results)."""
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.environ.get("FATHOM_SOURCE_DIR") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
EX = os.path.join(ROOT, "examples", "python")


def run(script, *args):
    r = subprocess.run([sys.executable, os.path.join(EX, script)] + list(args), capture_output=True, text=True,
                       cwd=tempfile.mkdtemp(), timeout=300)
    return r


class Examples(unittest.TestCase):
    def test_pid_random_search(self):
        r = run("pid_random_search.py", "--rounds", "2", "--envs", "4", "--seconds", "1")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("round 1: best return", r.stdout)

    def test_cem(self):
        out = os.path.join(tempfile.mkdtemp(), "curve.png")
        r = run("cem_velocity_tracking.py", "--iters", "2", "--envs", "16", "--episode", "1", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("iter  1", r.stdout)
        self.assertIn("held-out commands", r.stdout)


if __name__ == "__main__":
    unittest.main()
