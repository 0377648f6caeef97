#!/usr/bin/env python3
"""fathom never loses a user's data and never ends silently (issues 17, 19).

Runs the fathom CLI as a subprocess and asserts exit codes, messages, the
status in summary.json and which files survive:

- --force replaces only a directory fathom made (marker + manifest), never the
  current directory, a folder holding an input, a folder with files fathom did
  not write; a failed run keeps the previous one; a SIGKILLed run's folder
  holds whole CSV rows and can be replaced;
- a full filesystem (a 64 KiB tmpfs when it can be mounted, else RLIMIT_FSIZE)
  is exit 5 naming the file and the OS error, with no half-written file;
- SIGINT / SIGTERM stop at the end of a step with "status": "interrupted";
- a plugin that segfaults, aborts, overflows its stack, divides by zero,
  throws 42, hangs or calls exit(0) ends the run with a summary naming it.

Env: FATHOM (the binary), SRC (source tree), TEST_PLUGINS (folder of the
test plugins, with fathom_test_misbehave.so).
"""
import csv
import glob
import hashlib
import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

FATHOM = os.environ["FATHOM"]
SRC = os.environ["SRC"]
TEST_PLUGINS = os.environ["TEST_PLUGINS"]
MODEL = os.path.join(SRC, "models", "bluerov2_heavy", "bluerov2_heavy.urdf")
MISBEHAVE = os.path.join(TEST_PLUGINS, "fathom_test_misbehave.so")


def world_text(extra="", duration=2.0, name="w"):
    return f"""<?xml version="1.0"?>
<world name="{name}" seed="1">
  <physics step="0.001" duration="{duration}"/>
  <log rate="20"/>
  <vehicle name="rov" model="{MODEL}">
    <pose xyz="0 0 2" rpy="0 0 0"/>
    <plugin file="scripted_wrench"><constant from="0" to="1e9" wrench="5 0 0 0 0 0"/></plugin>
    <plugin file="hydrodynamics"/>
    <plugin file="restoring"/>
    {extra}
  </vehicle>
</world>
"""


def misbehave(mode, at=0.5, **kw):
    attrs = "".join(f' {k}="{v}"' for k, v in kw.items())
    return f'<plugin file="{MISBEHAVE}" mode="{mode}" at="{at}"{attrs}/>'


def run(args, cwd=None, timeout=120, preexec_fn=None):
    p = subprocess.run([FATHOM] + args, cwd=cwd, capture_output=True, text=True, timeout=timeout,
                       preexec_fn=preexec_fn)
    return p.returncode, p.stdout, p.stderr


def tree(d):
    """{relative path: sha256} of every file under d (hidden ones too)."""
    out = {}
    for root, _, files in os.walk(d):
        for f in files:
            p = os.path.join(root, f)
            with open(p, "rb") as fh:
                out[os.path.relpath(p, d)] = hashlib.sha256(fh.read()).hexdigest()
    return out


def read_json(path):
    with open(path) as f:
        return json.load(f)


def summary(d):
    return read_json(os.path.join(d, "summary.json"))


def csv_rows(path):
    """The data rows; asserts the file is whole rows of the header's width."""
    with open(path, "rb") as f:
        data = f.read()
    assert data.endswith(b"\n"), f"{path}: ends mid-row: {data[-80:]!r}"
    rows = list(csv.reader(data.decode().splitlines()))
    width = len(rows[0])
    for i, r in enumerate(rows[1:], 2):
        assert len(r) == width, f"{path}:{i}: {len(r)} cells, the header has {width}"
        [float(x) for x in r]
    return rows[1:]


class Base(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="fathom_safety_")
        self.addCleanup(shutil.rmtree, self.tmp, True)

    def write(self, rel, text):
        p = os.path.join(self.tmp, rel)
        os.makedirs(os.path.dirname(p), exist_ok=True)
        with open(p, "w") as f:
            f.write(text)
        return p

    def world(self, rel="w.world", **kw):
        return self.write(rel, world_text(**kw))


class Force(Base):
    def test_out_dot_in_the_users_folder_is_refused_and_keeps_every_file(self):
        user = os.path.join(self.tmp, "project")
        self.world("project/mission.world")
        self.write("project/notes.txt", "my notes\n")
        before = tree(user)
        rc, _, err = run(["run", "mission.world", "--out", ".", "--force", "--quiet"], cwd=user)
        self.assertEqual(rc, 2, err)
        self.assertIn("refusing to replace .", err)
        self.assertIn("current directory", err)
        self.assertEqual(tree(user), before)

    def test_identify_out_dot_is_refused_too(self):
        d = os.path.join(self.tmp, "runs")
        rc, _, err = run(["run", self.world(), "--out", d, "--quiet"])
        self.assertEqual(rc, 0, err)
        self.write("runs/notes.txt", "keep\n")
        before = tree(d)
        rc, _, err = run(["identify", "rov.csv", "--model", MODEL, "--structure", "decoupled", "--dofs", "u",
                          "--out", ".", "--force", "--quiet"], cwd=d)
        self.assertEqual(rc, 2, err)
        self.assertEqual(tree(d), before)

    def test_a_folder_with_a_stray_summary_json_is_not_a_run(self):
        d = os.path.join(self.tmp, "thesis")
        self.write("thesis/summary.json", "{}")
        self.write("thesis/thesis.tex", "\\documentclass{book}\n")
        self.write("thesis/figures/f1.png", "png")
        before = tree(d)
        rc, _, err = run(["run", self.world(), "--out", d, "--force", "--quiet"])
        self.assertEqual(rc, 2, err)
        self.assertIn("fathom did not make it", err)
        self.assertEqual(tree(d), before)

    def test_the_parent_of_the_world_file_is_never_replaced(self):
        # Even a folder fathom made: the world was put inside it afterwards.
        d = os.path.join(self.tmp, "run")
        rc, _, err = run(["run", self.world(), "--out", d, "--quiet"])
        self.assertEqual(rc, 0, err)
        w = self.world("run/worlds/mission.world")
        before = tree(d)
        rc, _, err = run(["run", w, "--out", d, "--force", "--quiet"])
        self.assertEqual(rc, 2, err)
        self.assertIn("an input of this run", err)
        self.assertEqual(tree(d), before)

    def test_a_file_the_user_added_to_a_run_is_never_removed(self):
        d = os.path.join(self.tmp, "run")
        w = self.world()
        rc, _, err = run(["run", w, "--out", d, "--quiet"])
        self.assertEqual(rc, 0, err)
        self.write("run/analysis.ipynb", "{}")
        before = tree(d)
        rc, _, err = run(["run", w, "--out", d, "--force", "--quiet"])
        self.assertEqual(rc, 2, err)
        self.assertIn("did not write (analysis.ipynb)", err)
        self.assertEqual(tree(d), before)

    def test_force_replaces_fathoms_own_run_and_leaves_nothing_behind(self):
        d = os.path.join(self.tmp, "run")
        w = self.world()
        rc, _, err = run(["run", w, "--out", d, "--quiet"])
        self.assertEqual(rc, 0, err)
        first = read_json(os.path.join(d, ".fathom-run"))
        rc, _, err = run(["run", w, "--out", d, "--force", "--quiet", "--duration", "1"])
        self.assertEqual(rc, 0, err)
        second = read_json(os.path.join(d, ".fathom-run"))
        self.assertEqual(second["tool"], "fathom")
        self.assertNotEqual(first["run_id"], second["run_id"])
        self.assertEqual(sorted(os.listdir(d)), [".fathom-manifest", ".fathom-run", "rov.csv", "summary.json"])
        self.assertEqual(len(csv_rows(os.path.join(d, "rov.csv"))), 21)  # the new, 1 s run
        self.assertEqual(sorted(os.listdir(self.tmp)), ["run", "w.world"])  # no sibling left

    def test_a_failed_run_keeps_the_previous_results(self):
        d = os.path.join(self.tmp, "run")
        w = self.world()
        rc, _, err = run(["run", w, "--out", d, "--quiet"])
        self.assertEqual(rc, 0, err)
        before = tree(d)
        cases = [(os.path.join(SRC, "tests", "data", "diverge.world"), 3, "diverged"),
                 (self.world("crash.world", extra=misbehave("segfault")), 4, "crashed")]
        for world, code, status in cases:
            with self.subTest(status=status):
                rc, _, err = run(["run", world, "--out", d, "--force", "--quiet"])
                self.assertEqual(rc, code, err)
                self.assertIn(f"the previous run in {d} is unchanged", err)
                self.assertEqual(tree(d), before)
                partial = glob.glob(d + ".partial-*")
                self.assertEqual(len(partial), 1, partial)
                self.assertEqual(summary(partial[0])["status"], status)
                shutil.rmtree(partial[0])

    def test_a_sigkilled_run_holds_whole_rows_and_can_be_replaced(self):
        d = os.path.join(self.tmp, "run")
        w = self.world(duration=1e5)
        p = subprocess.Popen([FATHOM, "run", w, "--out", d, "--quiet"], stderr=subprocess.DEVNULL)
        log = os.path.join(d, "rov.csv")
        deadline = time.time() + 60
        while time.time() < deadline and not (os.path.exists(log) and os.path.getsize(log) > 20000):
            time.sleep(0.2)
        p.send_signal(signal.SIGKILL)
        p.wait()
        rows = csv_rows(log)
        self.assertGreater(len(rows), 10)
        self.assertTrue(os.path.exists(os.path.join(d, ".fathom-run")))
        rc, _, err = run(["run", self.world(), "--out", d, "--force", "--quiet"])
        self.assertEqual(rc, 0, err)
        self.assertEqual(summary(d)["status"], "ok")
        self.assertEqual(len(csv_rows(log)), 41)


def fsize_limit(limit):
    def apply():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # writes past the limit fail with EFBIG instead
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return apply


class FullDisk(Base):
    def small_tmpfs(self):
        mnt = os.path.join(self.tmp, "small")
        os.makedirs(mnt)
        r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", mnt], capture_output=True)
        if r.returncode != 0:
            return None
        self.addCleanup(subprocess.run, ["umount", mnt])
        return mnt

    def assert_no_temporaries(self, d):
        left = [p for p in glob.glob(os.path.join(d, "**", "*.tmp"), recursive=True)]
        self.assertEqual(left, [])

    def test_a_full_filesystem_is_exit_5_with_the_file_and_the_reason(self):
        mnt = self.small_tmpfs()
        if mnt is None:
            self.skipTest("cannot mount a tmpfs here (not root?): the RLIMIT_FSIZE test below covers it")
        d = os.path.join(mnt, "run")
        rc, _, err = run(["run", self.world(duration=60), "--out", d, "--quiet"])
        self.assertEqual(rc, 5, err)
        self.assertIn(os.path.join(d, "rov.csv") + ": cannot write the log: No space left on device", err)
        csv_rows(os.path.join(d, "rov.csv"))  # whole rows only
        self.assert_no_temporaries(d)
        if os.path.exists(os.path.join(d, "summary.json")):
            self.assertEqual(summary(d)["status"], "write_failed")

    def test_a_file_size_limit_is_exit_5_too_and_the_log_keeps_whole_rows(self):
        d = os.path.join(self.tmp, "run")
        rc, _, err = run(["run", self.world(duration=60), "--out", d, "--quiet"], preexec_fn=fsize_limit(100000))
        self.assertEqual(rc, 5, err)
        self.assertIn(os.path.join(d, "rov.csv") + ": cannot write the log: File too large", err)
        rows = csv_rows(os.path.join(d, "rov.csv"))
        self.assertGreater(len(rows), 10)
        self.assertLessEqual(os.path.getsize(os.path.join(d, "rov.csv")), 100000)
        s = summary(d)
        self.assertEqual(s["status"], "write_failed")
        self.assertIn("File too large", s["message"])
        self.assert_no_temporaries(d)

    def test_render_frames_that_cannot_be_written_are_exit_5_and_never_half_files(self):
        d = os.path.join(self.tmp, "render")
        rc, _, err = run(["render", self.world(duration=1), "--out", d, "--quiet", "--size", "320x240", "--fps", "5"],
                         preexec_fn=fsize_limit(8000))
        self.assertEqual(rc, 5, err)
        self.assertRegex(err, r"frame_\d{5}\.png: cannot write .*\.tmp: File too large")
        for png in glob.glob(os.path.join(d, "frames", "*.png")):
            with open(png, "rb") as f:
                data = f.read()
            self.assertTrue(data.startswith(b"\x89PNG") and data.endswith(b"IEND\xaeB`\x82"), png)
        self.assert_no_temporaries(d)
        self.assertEqual(summary(d)["status"], "write_failed")


class Signals(Base):
    def interrupt(self, sig):
        d = os.path.join(self.tmp, "run")
        p = subprocess.Popen([FATHOM, "run", self.world(duration=1e5), "--out", d, "--quiet"],
                             stderr=subprocess.PIPE, text=True)
        log = os.path.join(d, "rov.csv")
        deadline = time.time() + 60
        while time.time() < deadline and not (os.path.exists(log) and os.path.getsize(log) > 2000):
            time.sleep(0.1)
        p.send_signal(sig)
        _, err = p.communicate(timeout=60)
        return p.returncode, err, d

    def test_sigint_and_sigterm_stop_at_a_step_with_a_summary(self):
        for sig, code, name in [(signal.SIGINT, 130, "SIGINT"), (signal.SIGTERM, 143, "SIGTERM")]:
            with self.subTest(signal=name):
                rc, err, d = self.interrupt(sig)
                self.assertEqual(rc, code, err)
                s = summary(d)
                self.assertEqual(s["status"], "interrupted")
                self.assertIn(f"interrupted by {name} at t=", s["message"])
                t = s["simulated_seconds"]
                self.assertGreater(t, 0.0)
                self.assertLess(t, 1e5)
                self.assertEqual(s["physics_steps"], round(t / 0.001))
                rows = csv_rows(os.path.join(d, "rov.csv"))
                # Every row up to the time reached, at 20 Hz, nothing after it.
                last = float(rows[-1][0])
                self.assertLessEqual(last, t + 1e-9)
                self.assertGreater(last, t - 0.05 - 1e-9)
                self.assertEqual(len(rows), int(round(last * 20)) + 1)
                self.assertIn("partial output kept in " + d, err)
                shutil.rmtree(d)


class Plugins(Base):
    def run_misbehaving(self, mode, *extra_args, **kw):
        d = os.path.join(self.tmp, mode)
        rc, _, err = run(["run", self.world(mode + ".world", extra=misbehave(mode, **kw)), "--out", d, "--quiet"]
                         + list(extra_args))
        return rc, err, d

    def assert_contained(self, mode, status, signame=None, rc_expected=4):
        rc, err, d = self.run_misbehaving(mode)
        self.assertEqual(rc, rc_expected, err)
        s = summary(d)
        self.assertEqual(s["status"], status)
        self.assertEqual(s["plugin"], "plugin 'test_misbehave' of vehicle 'rov'")
        self.assertEqual(s["callback"], "step")
        self.assertEqual(s["simulated_seconds"], 0.5)
        if signame:
            self.assertEqual(s["signal"], signame)
        self.assertIn(s["message"], err)
        # The rows computed before the crash are in the log: t = 0 ... 0.45 s.
        rows = csv_rows(os.path.join(d, "rov.csv"))
        self.assertEqual([float(r[0]) for r in rows], [k * 50 * 0.001 for k in range(10)])  # t = step * dt
        return s

    def test_crashes_are_contained_and_named(self):
        for mode, sig in [("segfault", "SIGSEGV"), ("abort", "SIGABRT"), ("stack_overflow", "SIGSEGV"),
                          ("fpe", "SIGFPE")]:
            with self.subTest(mode=mode):
                s = self.assert_contained(mode, "crashed", sig)
                self.assertTrue(s["message"].startswith(
                    "plugin 'test_misbehave' of vehicle 'rov' crashed in step at t=0.5 s: " + sig), s["message"])

    def test_throw_42_is_a_plugin_failure_not_terminate(self):
        rc, err, d = self.run_misbehaving("throw_int")
        self.assertEqual(rc, 4, err)
        s = summary(d)
        self.assertEqual(s["status"], "plugin_failed")
        self.assertIn("test_misbehave", s["message"])
        self.assertIn("threw an exception of type int (not a std::exception)", s["message"])
        self.assertIn("t=0.5 s", s["message"])

    def test_a_hung_plugin_is_stopped_by_the_watchdog(self):
        t0 = time.time()
        rc, err, d = self.run_misbehaving("hang", "--plugin-timeout", "1")
        wall = time.time() - t0
        self.assertEqual(rc, 4, err)
        s = summary(d)
        self.assertEqual(s["status"], "plugin_timeout")
        self.assertEqual(s["callback"], "step")
        self.assertEqual(s["message"], "plugin 'test_misbehave' of vehicle 'rov' did not return from step within "
                                       "1 s of wall time (called at t=0.5 s); --plugin-timeout sets the limit")
        self.assertLess(wall, 30)

    def test_a_slow_callback_within_the_timeout_is_not_stopped(self):
        rc, err, d = self.run_misbehaving("sleep", "--plugin-timeout", "3", seconds=1.2)
        self.assertEqual(rc, 0, err)
        self.assertEqual(summary(d)["status"], "ok")

    def test_exit_0_in_a_plugin_is_not_a_success(self):
        rc, err, d = self.run_misbehaving("exit")
        self.assertEqual(rc, 4, err)
        s = summary(d)
        self.assertEqual(s["status"], "plugin_exit")
        self.assertEqual(s["message"], "plugin 'test_misbehave' of vehicle 'rov' called exit() in step at t=0.5 s: "
                                       "a plugin must not end the process (docs/plugin-guide.md)")
        self.assertEqual(len(csv_rows(os.path.join(d, "rov.csv"))), 10)

    def test_a_crash_while_the_world_loads_names_the_plugin(self):
        for mode in ["segfault", "exit"]:
            with self.subTest(mode=mode):
                d = os.path.join(self.tmp, "load_" + mode)
                rc, _, err = run(["run", self.world("l.world", extra=misbehave(mode, at=-1)), "--out", d, "--quiet"])
                self.assertEqual(rc, 4, err)
                self.assertIn("plugin 'test_misbehave' of vehicle 'rov'", err)
                self.assertIn(" in configure", err)
                self.assertFalse(os.path.exists(d))


if __name__ == "__main__":
    unittest.main(verbosity=2)
