"""Reading a run directory (`fathom run --out DIR`, or World.open_logs)."""
import json
import os

import numpy as np


def read_summary(run_dir):
    """summary.json of a run directory as a dict."""
    with open(os.path.join(os.fspath(run_dir), "summary.json")) as f:
        return json.load(f)


def _read_csv(path):
    with open(path) as f:
        header = f.readline().strip()
        if not header:
            raise ValueError(path + ": empty log (no header row)")
        names = header.split(",")
        data = np.loadtxt(f, delimiter=",", ndmin=2, dtype=np.float64)
    if data.size == 0:
        data = np.zeros((0, len(names)))
    if data.shape[1] != len(names):
        raise ValueError("%s: %d columns in the header, %d in the rows" % (path, len(names), data.shape[1]))
    return {n: np.ascontiguousarray(data[:, i]) for i, n in enumerate(names)}


class RunLog(dict):
    """vehicle -> its log (columns as numpy arrays, or a pandas DataFrame);
    `.summary` holds summary.json (None if the run wrote none)."""
    summary = None


def read_log(run_dir, vehicle=None, pandas=None):
    """The CSV logs of a run directory.

    With `vehicle`, that vehicle's log; otherwise a RunLog: vehicle -> log,
    with `.summary`. A log is {column: float64 array} (t, x ... r, tau_X ...,
    then the plugins' columns), or a pandas DataFrame when pandas is
    importable (pandas=None) or asked for (pandas=True)."""
    run_dir = os.fspath(run_dir)
    if pandas is None or pandas:
        try:
            import pandas as pd
        except ImportError:
            if pandas:
                raise
            pd = None
    else:
        pd = None

    def load(name):
        cols = _read_csv(os.path.join(run_dir, name + ".csv"))
        return pd.DataFrame(cols) if pd is not None else cols

    if vehicle is not None:
        return load(vehicle)
    out = RunLog()
    summary_path = os.path.join(run_dir, "summary.json")
    if os.path.exists(summary_path):
        out.summary = read_summary(run_dir)
        names = list(out.summary.get("vehicles", {}).keys())
    else:
        names = sorted(f[:-4] for f in os.listdir(run_dir) if f.endswith(".csv"))
    for n in names:
        if os.path.exists(os.path.join(run_dir, n + ".csv")):
            out[n] = load(n)
    return out
