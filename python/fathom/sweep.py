"""Sweeps from Python (docs/sweeps.md, "From Python"): run a plan folder made by
`fathom sweep plan` on a Dask cluster, and read what `fathom sweep collect`
writes.

    from dask.distributed import Client, LocalCluster
    import fathom.sweep
    with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
        fathom.sweep.run("sweeps/lookahead", client=client)
    rows = fathom.sweep.collect("sweeps/lookahead")   # results.csv as dicts

Each Dask task is one chunk of runs given to `fathom sweep run DIR --only IDS`,
the same command a Slurm array task runs, so every run is exactly what
`fathom run` writes, lands in DIR/runs/<id>/ and is recorded in
DIR/status/<id>.json; finished runs are skipped, failed ones recorded. The
workers need the plan folder and the fathom executable at the same paths
(one machine, or a shared file system).
"""
import csv
import json
import os
import shutil
import subprocess

__all__ = ["run", "collect", "pending", "fathom_executable"]


def fathom_executable():
    """The fathom CLI: $FATHOM_EXE, else the build tree's bin/fathom beside this
    package (build/python/fathom -> build/bin/fathom), else `fathom` on PATH."""
    exe = os.environ.get("FATHOM_EXE")
    if exe:
        return exe
    here = os.path.dirname(os.path.abspath(__file__))
    tree = os.path.join(here, "..", "..", "bin", "fathom")
    if os.access(tree, os.X_OK):
        return os.path.abspath(tree)
    exe = shutil.which("fathom")
    if not exe:
        raise FileNotFoundError("the fathom executable was not found: set FATHOM_EXE or put fathom on PATH")
    return exe


def _ids(plan_dir):
    with open(os.path.join(plan_dir, "plan.csv"), newline="") as f:
        return [row["id"] for row in csv.DictReader(f)]


def _finished(plan_dir, run_id):
    try:
        with open(os.path.join(plan_dir, "status", run_id + ".json")) as f:
            json.load(f)
    except (OSError, ValueError):
        return False
    return os.path.isfile(os.path.join(plan_dir, "runs", run_id, "summary.json"))


def pending(plan_dir):
    """The ids of the plan's runs that are not finished (sweep/run_state.h's rule)."""
    plan_dir = os.path.abspath(plan_dir)
    return [i for i in _ids(plan_dir) if not _finished(plan_dir, i)]


def _run_chunk(exe, plan_dir, ids):
    """One Dask task: `fathom sweep run PLAN --only IDS --jobs 1 --quiet`."""
    p = subprocess.run([exe, "sweep", "run", plan_dir, "--only", ",".join(ids), "--jobs", "1", "--quiet"],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return ids, p.returncode, p.stderr


def _status_counts(plan_dir, ids):
    ok = failed = 0
    for i in ids:
        try:
            with open(os.path.join(plan_dir, "status", i + ".json")) as f:
                code = json.load(f)["exit_code"]
        except (OSError, ValueError, KeyError):
            continue
        ok += code == 0
        failed += code != 0
    return ok, failed


def run(plan_dir, client=None, chunk=1, jobs=None, timeout=None):
    """Runs the unfinished runs of the plan in `plan_dir`.

    client: a dask.distributed Client; each chunk of `chunk` runs is one task.
    Without a client, `fathom sweep run -j jobs` here (jobs: default the CPUs).
    timeout: seconds to wait for the Dask tasks (None: no limit).

    Returns {"ran": n, "ok": n, "failed": n, "skipped": n} for this call.
    Raises RuntimeError when a chunk's `fathom sweep run` fails as a whole
    (bad plan, exit 2, or interrupted), with its message; a run that fails is
    recorded in status/<id>.json, counted in "failed", and does not raise.
    """
    plan_dir = os.path.abspath(plan_dir)
    exe = fathom_executable()
    todo = pending(plan_dir)
    skipped = len(_ids(plan_dir)) - len(todo)
    if todo:
        if client is None:
            cmd = [exe, "sweep", "run", plan_dir, "--quiet"] + (["--jobs", str(int(jobs))] if jobs else [])
            p = subprocess.run(cmd, stderr=subprocess.PIPE, text=True)
            outcomes = [(todo, p.returncode, p.stderr)]
        else:
            chunk = max(1, int(chunk))
            chunks = [todo[k:k + chunk] for k in range(0, len(todo), chunk)]
            futures = client.map(_run_chunk, [exe] * len(chunks), [plan_dir] * len(chunks), chunks, pure=False)
            outcomes = client.gather(futures) if timeout is None else [f.result(timeout=timeout) for f in futures]
        for ids, code, err in outcomes:
            if code not in (0, 5):  # 5: every run ran, some failed (recorded)
                raise RuntimeError(f"fathom sweep run {plan_dir} --only {','.join(ids)}: exit {code}: {err.strip()}")
    ok, failed = _status_counts(plan_dir, todo)
    return {"ran": len(todo), "ok": ok, "failed": failed, "skipped": skipped}


def collect(plan_dir):
    """`fathom sweep collect PLAN`, then results.csv as a list of dicts (strings)."""
    plan_dir = os.path.abspath(plan_dir)
    p = subprocess.run([fathom_executable(), "sweep", "collect", plan_dir], stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"fathom sweep collect {plan_dir}: exit {p.returncode}: {p.stderr.strip()}")
    with open(os.path.join(plan_dir, "results.csv"), newline="") as f:
        return list(csv.DictReader(f))
