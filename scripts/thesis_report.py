#!/usr/bin/python3
"""Thesis comparison table and figures from the runs of worlds/thesis/*.world.

usage: /usr/bin/python3 scripts/thesis_report.py RUNS_DIR OUT_DIR [EULER_RUNS_DIR]
  RUNS_DIR  one folder per world (named after the world file, as
            scripts/reproduce_thesis.sh writes them), each with summary.json
            and <vehicle>.csv
  OUT_DIR   gets table.md and the PNG figures (results/thesis by default)
  EULER_RUNS_DIR  optional: the same worlds run with integrator="euler" (what
            fathom did before RK4 became the default); the table then says
            what the integrator changed, claim by claim

Figures: `fathom plot` draws each experiment's runs overlaid into
OUT_DIR/plots/<experiment>/ (scripts/reproduce_thesis.sh calls it; no Python
plotting needed). The report's own comparison figures (OUT_DIR/*.png) are
drawn in addition when python3-matplotlib is installed, and skipped, with a
note in the table, when it is not.

Every number in the table is computed here from fathom's own log and
summary.json metrics; the thesis figures are those of EXPERIMENTS.md /
thesis chapter 5. A claim is reported as HOLDS or DOES NOT HOLD by an explicit
test written beside it; a missing run is reported as MISSING.
"""
import json
import math
import os
import sys

import numpy as np

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    HAVE_MPL = True
except ImportError:
    HAVE_MPL = False

    class _NoFigure:
        """Stands in for matplotlib when it is missing: every figure call does nothing."""
        def __getattr__(self, name):
            return self

        def __call__(self, *a, **k):
            return self

        def __getitem__(self, k):
            return self

        def __iter__(self):
            return iter((self, self))

    plt = _NoFigure()

RUNS = sys.argv[1] if len(sys.argv) > 1 else "runs/thesis"
OUT = sys.argv[2] if len(sys.argv) > 2 else "results/thesis"
EULER_RUNS = sys.argv[3] if len(sys.argv) > 3 else None
os.makedirs(OUT, exist_ok=True)
DEG = 180.0 / math.pi
lines = []
verdicts = []


def w(s=""):
    lines.append(s)


def load(name):
    d = os.path.join(RUNS, name)
    sj = os.path.join(d, "summary.json")
    if not os.path.exists(sj):
        return None
    summ = json.load(open(sj))
    veh = list(summ["vehicles"].keys())[0]
    csv = os.path.join(d, summ["vehicles"][veh]["log"])
    with open(csv) as f:
        head = f.readline().strip().split(",")
    data = np.genfromtxt(csv, delimiter=",", skip_header=1)
    if data.ndim == 1:
        data = data[None, :]
    cols = {h: data[:, i] for i, h in enumerate(head)}
    cols["_summary"] = summ
    cols["_metrics"] = summ["vehicles"][veh].get("metrics", {})
    cols["_status"] = summ.get("status")
    return cols


def verdict(exp, claim, ok, detail):
    v = "HOLDS" if ok else "DOES NOT HOLD"
    verdicts.append((exp, claim, v, detail))
    w(f"- **{v}**: {claim} — {detail}")


def wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def win(r, t0, t1):
    return (r["t"] >= t0) & (r["t"] < t1)


def fmt(x, n=2):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    return f"{x:.{n}f}"


def savefig(fig, name):
    if not HAVE_MPL:
        return
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, name), dpi=110)
    plt.close(fig)


def missing(names):
    miss = [n for n in names if load(n) is None]
    if miss:
        w(f"MISSING runs: {', '.join(miss)}")
    return miss


def step_response(t, y, ref, t_step, t_end, y0, y1, band_frac=0.05):
    """Rise time to 90 % of the step, overshoot in % of the step, settling time
    (last entry into a band of band_frac * |step|) for a step y0 -> y1 at t_step."""
    m = (t >= t_step) & (t < t_end)
    tt, yy = t[m] - t_step, y[m]
    d = y1 - y0
    prog = (yy - y0) / d
    rise = tt[np.argmax(prog >= 0.9)] if np.any(prog >= 0.9) else float("nan")
    over = max(0.0, (np.max(prog) - 1.0) * 100.0)
    out = np.abs(prog - 1.0) > band_frac
    settle = tt[np.where(out)[0][-1] + 1] if np.any(out) and np.where(out)[0][-1] + 1 < len(tt) else (0.0 if not np.any(out) else float("nan"))  # nan: never settles
    final = np.mean(np.abs(yy[tt > (t_end - t_step - 3)] - y1))
    return rise, over, settle, final


# ------------------------------------------------------------------ E1
def e1():
    w("## E1 — MEDUSA planar, simple vs improved SMC (thesis §5.1.6)")
    w()
    w("References as in the thesis: ẋ_d = ẏ_d = 0.2 m/s (NED), turned into body-frame u_d, v_d and "
      "their derivatives by eq. 3.13–3.15 with the reference heading ψ_d = 1.5 cos(0.4 t) "
      "(`references` `<inertial_velocity>`). Controller model +25 %, noise power 1e-6, thrusters 0.1 s.")
    w()
    if missing(["e1_medusa_simple", "e1_medusa_improved"]):
        return
    rs = {c: load(f"e1_medusa_{c}") for c in ("simple", "improved")}
    w("| metric (t ≥ 10 s) | simple | improved | thesis |")
    w("|---|---|---|---|")
    res = {}
    for c, r in rs.items():
        m = win(r, 10, 1e9)
        dt = np.diff(r["t"][m]).mean()
        res[c] = {
            "dtau_X": np.sqrt(np.mean((np.diff(r["tau_X"][m]) / dt) ** 2)),
            "dtau_Y": np.sqrt(np.mean((np.diff(r["tau_Y"][m]) / dt) ** 2)),
            "dtau_N": np.sqrt(np.mean((np.diff(r["tau_N"][m]) / dt) ** 2)),
            "du": np.sqrt(np.mean((np.diff(r["u"][m]) / dt) ** 2)),
            "dv": np.sqrt(np.mean((np.diff(r["v"][m]) / dt) ** 2)),
            "rms_u": np.sqrt(np.mean((r["u"][m] - r["ref_u"][m]) ** 2)),
            "rms_yaw": np.sqrt(np.mean(r["err_yaw"][m] ** 2)) * DEG,
        }
        bad = np.abs(r["err_yaw"]) > 0.1
        idx = np.where(bad)[0]
        res[c]["t_yaw"] = r["t"][idx[-1] + 1] if len(idx) and idx[-1] + 1 < len(r["t"]) else (0.0 if not len(idx) else float("nan"))
    rows = [("RMS dτ_X/dt (N/s)", "dtau_X", "much smaller for improved"), ("RMS dτ_Y/dt (N/s)", "dtau_Y", "much smaller for improved"),
            ("RMS dτ_N/dt (N m/s)", "dtau_N", "much smaller for improved"), ("RMS du/dt (m/s²)", "du", "smoother for improved"),
            ("RMS dv/dt (m/s²)", "dv", "smoother for improved"), ("RMS u − u_d (m/s)", "rms_u", "-"),
            ("RMS ψ̃ (deg)", "rms_yaw", "-"), ("yaw convergence: last time abs ψ̃ > 0.1 rad (s, all t)", "t_yaw", "faster for improved")]
    for lab, k, th in rows:
        w(f"| {lab} | {fmt(res['simple'][k], 3)} | {fmt(res['improved'][k], 3)} | {th} |")
    w()
    s, i = res["simple"], res["improved"]
    verdict("E1", "improved SMC: much smaller high-frequency content in τ",
            all(i[k] < 0.5 * s[k] for k in ("dtau_X", "dtau_Y", "dtau_N")),
            f"RMS dτ/dt improved/simple = {i['dtau_X']/s['dtau_X']:.2f}, {i['dtau_Y']/s['dtau_Y']:.2f}, {i['dtau_N']/s['dtau_N']:.2f} (X, Y, N; test: all < 0.5)")
    verdict("E1", "improved SMC: smoother velocities", i["du"] < s["du"] and i["dv"] < s["dv"],
            f"RMS du/dt {i['du']:.3f} vs {s['du']:.3f}, dv/dt {i['dv']:.3f} vs {s['dv']:.3f} (improved vs simple)")
    ti = i["t_yaw"] if math.isfinite(i["t_yaw"]) else math.inf
    ts = s["t_yaw"] if math.isfinite(s["t_yaw"]) else math.inf
    verdict("E1", "improved SMC: faster yaw convergence", ti < ts,
            f"|ψ̃| stays < 0.1 rad from t = {fmt(i['t_yaw'],1)} s (improved) vs "
            + (f"{ts:.1f} s" if math.isfinite(ts) else "never within the run") + " (simple)"
            + ("; note: in fathom the simple SMC (Table 5.1) does not track ψ_d at all, unlike the thesis" if not math.isfinite(ts) else ""))
    w()
    fig, ax = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for k, a, u in (("tau_X", ax[0], "N"), ("tau_Y", ax[1], "N"), ("tau_N", ax[2], "N m")):
        for c, st in (("simple", "-"), ("improved", "-")):
            a.plot(rs[c]["t"], rs[c][k], st, lw=0.8, label=f"{c} SMC")
        a.set_ylabel(f"{k} ({u})")
        a.grid(True)
    ax[0].legend()
    ax[2].set_xlabel("t (s)")
    fig.suptitle("E1 MEDUSA: τ, simple vs improved SMC")
    savefig(fig, "e1_tau_simple_vs_improved.png")
    fig, ax = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for k, rk, a, u in (("u", "ref_u", ax[0], "m/s"), ("v", "ref_v", ax[1], "m/s"), ("yaw", "ref_yaw", ax[2], "rad")):
        a.plot(rs["simple"]["t"], rs["simple"][rk], "k--", lw=1, label="reference")
        for c in ("simple", "improved"):
            a.plot(rs[c]["t"], rs[c][k], lw=0.8, label=f"{c} SMC")
        a.set_ylabel(f"{k} ({u})")
        a.grid(True)
    ax[0].legend()
    ax[2].set_xlabel("t (s)")
    savefig(fig, "e1_velocities_yaw.png")
    w("Figures: `e1_tau_simple_vs_improved.png`, `e1_velocities_yaw.png`.")
    w()


# ------------------------------------------------------------------ E2
def e2():
    w("## E2 — BlueROV yaw steps, SMC vs PID (thesis §5.2.4, Fig. 5.7)")
    w()
    w("Steps: 0 → 90° at 5 s, → −45° at 25 s, → 0 at 45 s. Rise = time to 90 % of the step; "
      "settle = last exit from a ±5 % band; overshoot in % of the step.")
    w()
    if missing(["e2_yaw_steps_smc", "e2_yaw_steps_pid"]):
        return
    steps = [(5, 25, 0.0, math.pi / 2), (25, 45, math.pi / 2, -math.pi / 4), (45, 60, -math.pi / 4, 0.0)]
    w("| step | SMC rise / settle (s) | SMC overshoot | PID rise / settle (s) | PID overshoot |")
    w("|---|---|---|---|---|")
    agg = {"smc": [], "pid": []}
    rs = {c: load(f"e2_yaw_steps_{c}") for c in ("smc", "pid")}
    for (t0, t1, y0, y1) in steps:
        row = []
        for c in ("smc", "pid"):
            r = rs[c]
            yaw = np.unwrap(r["yaw"])
            res = step_response(r["t"], yaw, None, t0, t1, y0, y1)
            agg[c].append(res)
            row.append(f"{fmt(res[0],1)} / {fmt(res[2],1)} | {fmt(res[1],1)} %")
        w(f"| {y0*DEG:.0f}° → {y1*DEG:.0f}° | " + " | ".join(row) + " |")
    w()
    sm, pi = np.array(agg["smc"]), np.array(agg["pid"])
    verdict("E2", "SMC reaches the reference sooner than PID", np.nanmean(sm[:, 2]) < np.nanmean(pi[:, 2]),
            f"mean settling {np.nanmean(sm[:,2]):.1f} s (SMC) vs {np.nanmean(pi[:,2]):.1f} s (PID); mean rise {np.nanmean(sm[:,0]):.1f} vs {np.nanmean(pi[:,0]):.1f} s")
    verdict("E2", "SMC has little or no overshoot (≤ PID's, and < 5 %)", np.max(sm[:, 1]) < 5 and np.mean(sm[:, 1]) <= np.mean(pi[:, 1]),
            f"max overshoot {np.max(sm[:,1]):.1f} % (SMC) vs {np.max(pi[:,1]):.1f} % (PID)")
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(rs["smc"]["t"], rs["smc"]["ref_yaw"] * DEG, "k--", label="ψ_d")
    for c in ("smc", "pid"):
        ax.plot(rs[c]["t"], rs[c]["yaw"] * DEG, label=f"ψ {c.upper()}")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("yaw (deg)")
    ax.grid(True)
    ax.legend()
    ax.set_title("E2 yaw references, SMC vs PID")
    savefig(fig, "e2_yaw_steps.png")
    w()
    w("Figure: `e2_yaw_steps.png`.")
    w()


# ------------------------------------------------------------------ E3/E4
def e34(exp, var, label):
    w(f"## {exp} — BlueROV {label} steps 0 → 0.5 m/s → 0, yaw held at 0 (thesis §5.2.4)")
    w()
    names = [f"{exp.lower()}_{label}_steps_{c}" for c in ("smc", "pid")]
    if missing(names):
        return
    rs = {c: load(f"{exp.lower()}_{label}_steps_{c}") for c in ("smc", "pid")}
    w("| controller | rise 90 % (s) | overshoot | settle ±5 % (s) | mean abs error last 3 s of the step (m/s) | max abs yaw error (deg) |")
    w("|---|---|---|---|---|---|")
    res = {}
    for c, r in rs.items():
        res[c] = step_response(r["t"], r[var], None, 3, 17, 0.0, 0.5)
        w(f"| {c.upper()} | {fmt(res[c][0],1)} | {fmt(res[c][1],1)} % | {fmt(res[c][2],1)} | {fmt(res[c][3],3)} | {fmt(np.max(np.abs(wrap(r['yaw'])))*DEG,2)} |")
    w()
    ok = all(res[c][3] < 0.05 for c in res)
    verdict(exp, "both reach the reference", ok, f"final mean |error| SMC {res['smc'][3]:.3f}, PID {res['pid'][3]:.3f} m/s (test: < 0.05)")
    a, b = res["smc"][0], res["pid"][0]
    verdict(exp, "similar rise (within a factor 2)", max(a, b) / min(a, b) < 2.0 if min(a, b) > 0 else False,
            f"rise SMC {a:.1f} s, PID {b:.1f} s")
    if var == "u":
        fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        ax[0].plot(rs["smc"]["t"], rs["smc"]["ref_u"], "k--", label="u_d")
        for c in ("smc", "pid"):
            ax[0].plot(rs[c]["t"], rs[c]["u"], label=f"u {c.upper()}")
        ax[0].set_ylabel("surge (m/s)")
        ax[0].legend()
        ax[0].grid(True)
        for i in range(1, 5):
            ax[1].plot(rs["smc"]["t"], rs["smc"][f"rpm_{i}"] / 3200 * 100, lw=0.8, label=f"T{i}")
        ax[1].axhline(100, color="r", ls=":")
        ax[1].axhline(-100, color="r", ls=":", label="saturation")
        ax[1].set_ylabel("RPM (%) SMC")
        ax[1].set_xlabel("t (s)")
        ax[1].legend(ncol=5)
        ax[1].grid(True)
        savefig(fig, "e3_surge_steps.png")
        w()
        w("Figure: `e3_surge_steps.png` (surge vs reference; horizontal thrusters' RPM in %, SMC).")
    w()


# ------------------------------------------------------------------ E5
def e5():
    w("## E5 — BlueROV yaw hold, 1 N m yaw torque from 20 s to 40 s (thesis §5.2.4, Table 5.4)")
    w()
    variants = [("eps0p1", "SMC ε_ψ = 0.1", 0.2, 20.7, 19.3), ("eps0p9", "SMC ε_ψ = 0.9", 2.8, 16.1, 4.1),
                ("eps5p0", "SMC ε_ψ = 5.0", 10.9, 18.0, 3.9)]
    names = [f"e5_disturbance_smc_{v[0]}" for v in variants] + ["e5_disturbance_pid"]
    if missing(names):
        return
    w("Undisturbed: t ∈ [5, 20) ∪ [45, 60) s; disturbed: t ∈ [20, 40) s. Values in degrees, fathom / thesis.")
    w()
    w("| controller | undisturbed max abs ψ̃ | disturbed max abs ψ̃ | disturbed abs mean ψ̃ |")
    w("|---|---|---|---|")
    res = {}
    for key, lab, tu, td, tm in variants + [("pid", "PID", None, None, 69.0)]:
        r = load(f"e5_disturbance_smc_{key}" if key != "pid" else "e5_disturbance_pid")
        e = wrap(r["yaw"] - r["ref_yaw"]) if "ref_yaw" in r else wrap(r["yaw"])
        mu = win(r, 5, 20) | win(r, 45, 60)
        md = win(r, 20, 40)
        res[key] = (np.max(np.abs(e[mu])) * DEG, np.max(np.abs(e[md])) * DEG, abs(np.mean(e[md])) * DEG, r)
        th = lambda x: "–" if x is None else f"{x}"
        w(f"| {lab} | {res[key][0]:.2f} / {th(tu)} | {res[key][1]:.2f} / {th(td)} | {res[key][2]:.2f} / {th(tm)}{' (constant error)' if key=='pid' else ''} |")
    w()
    u = [res[k][0] for k in ("eps0p1", "eps0p9", "eps5p0")]
    m = [res[k][2] for k in ("eps0p1", "eps0p9", "eps5p0")]
    verdict("E5", "undisturbed chattering grows with ε_ψ (0.1 < 0.9 < 5.0)", u[0] < u[1] < u[2], f"{u[0]:.2f}, {u[1]:.2f}, {u[2]:.2f}°")
    verdict("E5", "disturbed mean error falls with ε_ψ (0.1 ≫ 0.9 ≥ 5.0 roughly)", m[0] > m[1] and m[0] > m[2] and m[2] <= 1.5 * m[1],
            f"{m[0]:.2f}, {m[1]:.2f}, {m[2]:.2f}°")
    verdict("E5", "PID keeps a large constant error under the disturbance (larger than every SMC's mean)",
            res["pid"][2] > max(m) and res["pid"][2] > 10, f"PID {res['pid'][2]:.1f}° (thesis 69°)")
    fig, ax = plt.subplots(figsize=(8, 4))
    for k, lab in (("eps0p1", "SMC ε=0.1"), ("eps0p9", "SMC ε=0.9"), ("eps5p0", "SMC ε=5.0"), ("pid", "PID")):
        r = res[k][3]
        ax.plot(r["t"], wrap(r["yaw"]) * DEG, lw=0.9, label=lab)
    ax.axvspan(20, 40, color="0.9", label="1 N m disturbance")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("yaw (deg), ψ_d = 0")
    ax.grid(True)
    ax.legend()
    savefig(fig, "e5_disturbance.png")
    w()
    w("Figure: `e5_disturbance.png`.")
    w()


# ------------------------------------------------------------------ E6-E8
def lawnmower_path(legs=4, length=20, spacing=5, r=2.5):
    pts = []
    for k in range(legs):
        y = k * spacing
        xs = np.linspace(0, length, 50) if k % 2 == 0 else np.linspace(length, 0, 50)
        pts += [(x, y) for x in xs]
        if k < legs - 1:
            cx = length if k % 2 == 0 else 0.0
            sgn = 1 if k % 2 == 0 else -1
            for a in np.linspace(-np.pi / 2, np.pi / 2, 30):
                pts.append((cx + sgn * r * np.cos(a), y + r + r * np.sin(a)))
    return np.array(pts)


def star_path(R=10):
    ang = [k * 4 * np.pi / 5 for k in range(6)]
    return np.array([(R * np.cos(a), R * np.sin(a)) for a in ang])


def circle_path(R=5):
    a = np.linspace(0, 2 * np.pi, 200)
    return np.c_[R * np.cos(a), R * np.sin(a)]


def pf(exp, shape, title, thesis, guid, path):
    w(f"## {exp} — {title}")
    w()
    w("| speed | SMC max abs cte after approach (m) | PID | thesis SMC | thesis PID | SMC / PID path completed |")
    w("|---|---|---|---|---|---|")
    figs = []
    for sp in ("0p3", "1p0"):
        names = [f"{exp.lower()}_{shape}_u{sp}_{c}" for c in ("smc", "pid")]
        if missing(names):
            continue
        rs = {c: load(n) for c, n in zip(("smc", "pid"), names)}
        mt = {c: rs[c]["_metrics"][guid] for c in rs}
        cte = {c: mt[c].get("max_abs_cte_after_approach") for c in rs}
        comp = {c: mt[c].get("path_completed") for c in rs}
        ts, tp = thesis[sp]
        w(f"| {sp.replace('p','.')} m/s | {fmt(cte['smc'])} | {fmt(cte['pid'])} | {ts} | {tp} | {fmt(comp['smc'],3)} / {fmt(comp['pid'],3)} |")
        ok = cte["smc"] is not None and cte["pid"] is not None and cte["smc"] < cte["pid"]
        verdicts.append((exp, f"u = {sp.replace('p','.')} m/s: SMC max cte < PID's", "HOLDS" if ok else "DOES NOT HOLD",
                         f"{fmt(cte['smc'])} vs {fmt(cte['pid'])} m"))
        if exp == "E7" and sp == "1p0":
            ok2 = comp["pid"] is not None and comp["pid"] < 0.99
            verdicts.append((exp, "u = 1.0 m/s: PID loses the path after corner 2", "HOLDS" if ok2 else "DOES NOT HOLD",
                             f"PID completed {fmt(comp['pid'],3)} of the path, max cte {fmt(cte['pid'])} m"))
            ok3 = comp["smc"] is not None and comp["smc"] >= 0.99
            verdicts.append((exp, "u = 1.0 m/s: SMC completes the star", "HOLDS" if ok3 else "DOES NOT HOLD",
                             f"SMC completed {fmt(comp['smc'],3)}, max cte {fmt(cte['smc'])} m (thesis 1.9 m)"))
        fig, ax = plt.subplots(1, 2, figsize=(11, 4.5), gridspec_kw={"width_ratios": [1, 1.4]})
        ax[0].plot(path[:, 1], path[:, 0], "k--", lw=1, label="path")
        for c in ("smc", "pid"):
            ax[0].plot(rs[c]["y"], rs[c]["x"], lw=1, label=c.upper())
        ax[0].set_xlabel("y east (m)")
        ax[0].set_ylabel("x north (m)")
        ax[0].axis("equal")
        ax[0].grid(True)
        ax[0].legend()
        for c in ("smc", "pid"):
            ax[1].plot(rs[c]["t"], rs[c]["cte"], lw=0.9, label=c.upper())
        ax[1].set_xlabel("t (s)")
        ax[1].set_ylabel("cross-track error (m)")
        ax[1].grid(True)
        ax[1].legend()
        fig.suptitle(f"{exp} {shape}, {sp.replace('p','.')} m/s")
        fn = f"{exp.lower()}_{shape}_u{sp}.png"
        savefig(fig, fn)
        figs.append(fn)
        if exp == "E7" and sp == "1p0":
            r = rs["smc"]
            fig, ax = plt.subplots(figsize=(8, 3.5))
            for i in range(1, 5):
                ax.plot(r["t"], r[f"rpm_{i}"] / 3200 * 100, lw=0.8, label=f"T{i}")
            ax.axhline(100, color="r", ls=":", label="saturation")
            ax.axhline(-100, color="r", ls=":")
            ax.set_xlabel("t (s)")
            ax.set_ylabel("RPM (%)")
            ax.grid(True)
            ax.legend(ncol=5)
            ax.set_title("E7 star 1.0 m/s, SMC: horizontal thrusters")
            savefig(fig, "e7_star_u1p0_smc_rpm.png")
            figs.append("e7_star_u1p0_smc_rpm.png")
    w()
    for v in verdicts:
        if v[0] == exp:
            w(f"- **{v[2]}**: {v[1]} — {v[3]}")
    w()
    w("Figures (top view path vs trajectory, cross-track error vs time): " + ", ".join(f"`{f}`" for f in figs) + ".")
    w()


# ------------------------------------------------------------------ E9
def e9():
    w("## E9 — thruster saturation, static vs QP allocation (thesis §5.2.5)")
    w()
    w("Planar 3-DOF BlueROV (mode=\"planar\"), SMC surge to 1.0 m/s, PID yaw rate to 80 °/s for 15 s ≤ t < 75 s. "
      "Static = pseudo-inverse with each thruster clipped (the thesis's description); QP = eq. 2.45 with Q1. "
      "Window for the averages: 30 s ≤ t < 75 s.")
    w()
    if missing(["e9_saturation_static", "e9_saturation_qp"]):
        return
    rs = {a: load(f"e9_saturation_{a}") for a in ("static", "qp")}
    w("| allocation | mean u (m/s) | surge error (m/s) | std u (m/s) | mean r (°/s) | yaw-rate error (°/s) | thrusters saturated > 50 % of the window | thesis |")
    w("|---|---|---|---|---|---|---|---|")
    res = {}
    th = {"static": "yaw rate reached; surge chatters around 0.5 m/s", "qp": "surge err ≈ 0.3 m/s, yaw-rate err ≈ 21 °/s, T2 and T4 saturate"}
    for a, r in rs.items():
        m = win(r, 30, 75)
        sat = [i for i in range(1, 5) if np.mean(np.abs(r[f"rpm_{i}"][m]) >= 0.99 * 3200) > 0.5]
        res[a] = dict(u=np.mean(r["u"][m]), eu=abs(1.0 - np.mean(r["u"][m])), su=np.std(r["u"][m]), r=np.mean(r["r"][m]) * DEG,
                      er=abs(80 - np.mean(r["r"][m]) * DEG), sat=sat)
        x = res[a]
        w(f"| {a} | {x['u']:.2f} | {x['eu']:.2f} | {x['su']:.3f} | {x['r']:.1f} | {x['er']:.1f} | {', '.join('T%d' % i for i in sat) or 'none'} | {th[a]} |")
    w()
    s, q = res["static"], res["qp"]
    verdict("E9", "static: yaw rate reached (error < 5 °/s)", s["er"] < 5, f"yaw-rate error {s['er']:.1f} °/s")
    verdict("E9", "static: surge falls to about 0.5 m/s (0.3–0.7)", 0.3 <= s["u"] <= 0.7, f"mean u {s['u']:.2f} m/s, std {s['su']:.3f}")
    verdict("E9", "QP with Q1: smaller surge error than static", q["eu"] < s["eu"], f"{q['eu']:.2f} vs {s['eu']:.2f} m/s (thesis QP ≈ 0.3)")
    verdict("E9", "QP with Q1: yaw rate gives way (error > 5 °/s)", q["er"] > 5, f"{q['er']:.1f} °/s (thesis ≈ 21)")
    verdict("E9", "QP with Q1: thrusters 2 and 4 saturate", set([2, 4]).issubset(q["sat"]), f"saturated: {q['sat']}")
    fig, ax = plt.subplots(3, 2, figsize=(12, 8), sharex=True)
    for j, a in enumerate(("static", "qp")):
        r = rs[a]
        ax[0, j].plot(r["t"], r["ref_u"], "k--", label="u_d")
        ax[0, j].plot(r["t"], r["u"], label="u")
        ax[0, j].set_ylabel("surge (m/s)")
        ax[1, j].plot(r["t"], r["ref_r"] * DEG, "k--", label="r_d")
        ax[1, j].plot(r["t"], r["r"] * DEG, label="r")
        ax[1, j].set_ylabel("yaw rate (°/s)")
        for i in range(1, 5):
            ax[2, j].plot(r["t"], r[f"rpm_{i}"] / 3200 * 100, lw=0.8, label=f"T{i}")
        ax[2, j].axhline(100, color="r", ls=":")
        ax[2, j].axhline(-100, color="r", ls=":")
        ax[2, j].set_ylabel("RPM (%)")
        ax[2, j].set_xlabel("t (s)")
        ax[0, j].set_title(f"{a} allocation")
        for k in range(3):
            ax[k, j].grid(True)
            ax[k, j].legend(fontsize=7, ncol=4)
    savefig(fig, "e9_saturation.png")
    w()
    w("Figure: `e9_saturation.png` (surge and yaw rate vs reference, RPM in % with the ±100 % saturation lines).")
    w()


# ------------------------------------------------------------------ E10
def e10():
    w("## E10 — real-tank paths with DVL+IMU dead reckoning, no sway control (thesis §6.2.2)")
    w()
    w("BlueROV2 Heavy, Aguiar, SMC on u and yaw only, `state_sensor mode=\"dead_reckoning\"`. "
      "Lawnmower 4 × 4 m legs, 1.5 m apart, half-circle turns of 0.75 m at 0.1 m/s; circle of radius 1.5 m at 0.2 m/s "
      "(sizes chosen by fathom). 'estimated' cte is the guidance's, from the dead-reckoned position (what the thesis "
      "could measure); 'true' is from the simulator's true position.")
    w()
    if missing(["e10_lawnmower_tank", "e10_circle_tank"]):
        return
    lm, ci = load("e10_lawnmower_tank"), load("e10_circle_tank")
    # Lawnmower: sections alternate leg (even) and half-circle turn (odd); turn k is about
    # (4, 0.75 + 1.5 k) for even k, (0, ...) for odd k, radius 0.75.
    arc = (lm["section"].astype(int) % 2) == 1
    est_arc = float(np.max(np.abs(lm["cte"][arc]))) if np.any(arc) else float("nan")
    true_arc = float("nan")
    if np.any(arc):
        k = (lm["section"][arc].astype(int) - 1) // 2
        cx = np.where(k % 2 == 0, 4.0, 0.0)
        cy = 0.75 + 1.5 * k
        true_arc = float(np.max(np.abs(np.hypot(lm["x"][arc] - cx, lm["y"][arc] - cy) - 0.75)))
    m = lm["_metrics"].get("aguiar", {})
    mc = ci["_metrics"].get("aguiar", {})
    after = ci["t"] >= 5.0  # after the start transient
    est_mean = float(np.mean(np.abs(ci["cte"][after])))
    true_mean = float(np.mean(np.abs(np.hypot(ci["x"][after] - 0.0, ci["y"][after] - 1.5) - 1.5)))
    w("| path | metric | estimated (DR) | true | thesis | path completed |")
    w("|---|---|---|---|---|---|")
    w(f"| lawnmower 0.1 m/s | max abs cte on the turns (m) | {fmt(est_arc, 3)} | {fmt(true_arc, 3)} | 0.1 | {fmt(m.get('path_completed'), 3)} |")
    w(f"| circle 0.2 m/s | mean abs cte, t ≥ 5 s (m) | {fmt(est_mean, 3)} | {fmt(true_mean, 3)} | 0.11 | {fmt(mc.get('path_completed'), 3)} |")
    w()
    verdict("E10", "lawnmower: max cte on the turns about 0.1 m (test: estimated 0.05–0.2 m)",
            0.05 <= est_arc <= 0.2, f"estimated {fmt(est_arc, 3)} m, true {fmt(true_arc, 3)} m (thesis 0.1 m)")
    verdict("E10", "circle: mean cte about 0.11 m (test: estimated 0.055–0.22 m)",
            0.055 <= est_mean <= 0.22, f"estimated {fmt(est_mean, 3)} m, true {fmt(true_mean, 3)} m (thesis 0.11 m)")
    def done(mt):
        ct = mt.get("completion_time")
        return ct is not None and math.isfinite(ct) and (mt.get("path_completed") or 0) >= 0.9
    verdict("E10", "both paths completed (test: mission finished and the vehicle's progress ≥ 0.9 of the path)",
            done(m) and done(mc),
            f"lawnmower {fmt(m.get('path_completed'), 3)} at t = {fmt(m.get('completion_time'), 1)} s, "
            f"circle {fmt(mc.get('path_completed'), 3)} at t = {fmt(mc.get('completion_time'), 1)} s")
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    for a, r, p, ttl in ((ax[0], lm, lawnmower_path(4, 4, 1.5, 0.75), "lawnmower 0.1 m/s"),
                         (ax[1], ci, np.c_[1.5 * np.cos(np.linspace(0, 2 * np.pi, 200)), 1.5 + 1.5 * np.sin(np.linspace(0, 2 * np.pi, 200))], "circle 0.2 m/s")):
        a.plot(p[:, 1], p[:, 0], "k--", lw=1, label="path")
        a.plot(r["y"], r["x"], lw=1, label="true")
        if "y_meas" in r:
            a.plot(r["y_meas"], r["x_meas"], lw=0.8, label="dead reckoning")
        a.set_xlabel("y east (m)")
        a.set_ylabel("x north (m)")
        a.axis("equal")
        a.grid(True)
        a.legend()
        a.set_title(ttl)
    savefig(fig, "e10_tank_paths.png")
    w("Figure: `e10_tank_paths.png`.")
    w()


def evaluate():
    """Every experiment's section and verdicts, from the runs in RUNS."""
    for f in (e1, e2, lambda: e34("E3", "u", "surge"), lambda: e34("E4", "v", "sway"), e5):
        try:
            f()
        except Exception as ex:  # a broken experiment must not hide the others
            w(f"ERROR while evaluating: {ex!r}")
            w()
    for args in (("E6", "lawnmower", "lawnmower, Aguiar, sway ref 0 (thesis Fig. 5.12–5.15)",
                  {"0p3": ("0.1", "0.5"), "1p0": ("0.9", "2.5")}, "aguiar", lawnmower_path()),
                 ("E7", "star", "star (5 corners), Aguiar, sway ref 0 (thesis Fig. 5.16–5.20)",
                  {"0p3": ("0.4", "2.0"), "1p0": ("1.9", "loses the path")}, "aguiar", star_path()),
                 ("E8", "circle", "circle, Rómulo, yaw towards the centre (thesis Fig. 5.21–5.22)",
                  {"0p3": ("0.02", "0.10"), "1p0": ("0.11", "0.27")}, "romulo", circle_path())):
        try:
            pf(*args)
        except Exception as ex:
            w(f"ERROR while evaluating {args[0]}: {ex!r}")
            w()
    try:
        e9()
    except Exception as ex:
        w(f"ERROR while evaluating E9: {ex!r}")
    try:
        e10()
    except Exception as ex:
        w(f"ERROR while evaluating E10: {ex!r}")
        w()


def ledger_worst(runs):
    """Largest relative energy-ledger mismatch over the runs in `runs` (None if none)."""
    worst = None
    for n in sorted(os.listdir(runs)) if os.path.isdir(runs) else []:
        sj = os.path.join(runs, n, "summary.json")
        if not os.path.exists(sj):
            continue
        for v in json.load(open(sj))["vehicles"].values():
            e = v.get("energy", {}).get("relative_mismatch")
            if e is not None:
                worst = e if worst is None else max(worst, e)
    return worst


def integrator_change():
    """Reruns the evaluation on EULER_RUNS (figures to a scratch folder) and
    writes, claim by claim, what RK4 (the default) changed against Euler."""
    global RUNS, OUT, lines, verdicts
    import tempfile
    saved = (RUNS, OUT, lines, verdicts)
    with tempfile.TemporaryDirectory() as scratch:
        RUNS, OUT, lines, verdicts = EULER_RUNS, scratch, [], []
        evaluate()
        euler = verdicts
    RUNS, OUT, lines, verdicts = saved
    cell = lambda x: x.replace("|", chr(92) + "|")
    w("## What the integrator changed")
    w()
    w("fathom integrates with RK4 by default since issue 12 (Bullet's semi-implicit Euler before). The same "
      "worlds run with `--set physics.integrator=euler` give, claim by claim (a row in bold changed its verdict):")
    w()
    w("| exp | claim | rk4 (default) | euler | measured, rk4 | measured, euler |")
    w("|---|---|---|---|---|---|")
    by_claim = {(v[0], v[1]): v for v in euler}
    for v in verdicts:
        e = by_claim.get((v[0], v[1]))
        ev, ed = (e[2], e[3]) if e else ("MISSING", "")
        b = "**" if ev != v[2] else ""
        w(f"| {b}{v[0]}{b} | {b}{cell(v[1])}{b} | {v[2]} | {ev} | {cell(v[3])} | {cell(ed)} |")
    r, eu = ledger_worst(RUNS), ledger_worst(EULER_RUNS)
    w()
    if r is not None and eu is not None:
        w(f"Largest relative energy-ledger mismatch over the runs (the integration error the ledger sees): "
          f"rk4 {r:.2e}, euler {eu:.2e}.")
    w()


def main():
    w("# fathom vs thesis: the chapter-5 experiments")
    w()
    w(f"Generated by `scripts/thesis_report.py` from the runs in `{RUNS}`. Absolute numbers differ from the "
      "thesis (Gazebo/ROS there, fathom here); the claims compared are its orderings and trends.")
    w()
    w("Figures: `plots/<experiment>/` holds `fathom plot`'s figures of each experiment's runs overlaid (top view "
      "with the path, states against references, tau, thrusters and saturation, cross-track error). " +
      ("The comparison figures named below are drawn by this script with matplotlib."
       if HAVE_MPL else "python3-matplotlib is not installed, so the comparison figures named below were not drawn; "
       "`fathom plot`'s show the same runs."))
    w()
    evaluate()
    if EULER_RUNS and os.path.isdir(EULER_RUNS):
        integrator_change()
    w("## Summary of the claims")
    w()
    w("| exp | claim | in fathom | measured |")
    w("|---|---|---|---|")
    for v in verdicts:
        w(f"| {v[0]} | {v[1]} | {v[2]} | {v[3].replace('|', chr(92) + '|')} |")
    n_ok = sum(v[2] == "HOLDS" for v in verdicts)
    w()
    w(f"{n_ok} of {len(verdicts)} claims hold.")
    open(os.path.join(OUT, "table.md"), "w").write("\n".join(lines) + "\n")
    print(f"wrote {os.path.join(OUT, 'table.md')} ({n_ok}/{len(verdicts)} claims hold)")


if __name__ == "__main__":
    main()
