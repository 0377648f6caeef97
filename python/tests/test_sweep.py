"""fathom.sweep.run with a Dask distributed client on a LocalCluster: every run
of a small plan, the same results as `fathom sweep run` here, resumable."""
import csv
import os
import subprocess
import tempfile

import pytest

import fathom.sweep

ROOT = os.environ.get("FATHOM_SOURCE_DIR") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))

WORLD = os.path.join(ROOT, "tests", "data", "sweep_tiny.world")
SWEEP = """<sweep name="dask_check" world="{world}">
  <design type="random" samples="3" seed="5"/>
  <set path="physics.duration" value="0.5"/>
  <parameter path="water.density" uniform="990 1030"/>
  <parameter path="vehicle[rov].plugin[scripted_wrench].constant.wrench"><value>20 0 0 0 0 5</value><value>1e15 0 0 0 0 0</value></parameter>
  <metric name="x" path="vehicles.rov.final_state.x"/>
</sweep>
"""


def _plan(tmp, name):
    with open(os.path.join(tmp, "tiny.sweep"), "w") as f:
        f.write(SWEEP.format(world=WORLD))
    out = os.path.join(tmp, name)
    subprocess.run([fathom.sweep.fathom_executable(), "sweep", "plan", os.path.join(tmp, "tiny.sweep"), "--out", out],
                   check=True, stderr=subprocess.PIPE)
    return out


def _without_wall(rows):
    return [{k: v for k, v in r.items() if k != "wall_seconds"} for r in rows]


def test_dask_local_cluster_runs_the_plan():
    import distributed  # Debian python3-distributed (scripts/setup.sh): missing is a failure, not a skip
    with tempfile.TemporaryDirectory() as tmp:
        dask_plan, local_plan = _plan(tmp, "dask"), _plan(tmp, "local")
        assert fathom.sweep.pending(dask_plan) == ["0000", "0001", "0002"]
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
                distributed.Client(cluster) as client:
            r = fathom.sweep.run(dask_plan, client=client, timeout=120)
            assert r["ran"] == 3 and r["skipped"] == 0 and r["ok"] + r["failed"] == 3
            # Resumable: nothing left, nothing submitted.
            assert fathom.sweep.run(dask_plan, client=client, timeout=120) == {"ran": 0, "ok": 0, "failed": 0, "skipped": 3}
        assert fathom.sweep.pending(dask_plan) == []
        local = fathom.sweep.run(local_plan, jobs=2)
        assert (local["ok"], local["failed"]) == (r["ok"], r["failed"])
        a, b = fathom.sweep.collect(dask_plan), fathom.sweep.collect(local_plan)
        assert len(a) == 3
        assert _without_wall(a) == _without_wall(b)
        for row in a:
            with open(os.path.join(dask_plan, "runs", row["id"], "rov.csv"), "rb") as f1, \
                    open(os.path.join(local_plan, "runs", row["id"], "rov.csv"), "rb") as f2:
                assert f1.read() == f2.read()
            assert row["status"] == ("diverged" if row["vehicle[rov].plugin[scripted_wrench].constant.wrench"].startswith("1e15") else "ok")
            if row["status"] == "ok":
                assert float(row["x"]) > 0.01


def test_errors_name_the_plan():
    with tempfile.TemporaryDirectory() as tmp:
        with pytest.raises(FileNotFoundError):
            fathom.sweep.pending(os.path.join(tmp, "nothing"))
        with pytest.raises(RuntimeError, match="cannot read the plan"):
            fathom.sweep.collect(os.path.join(tmp, "nothing"))
