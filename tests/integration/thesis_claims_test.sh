#!/usr/bin/env bash
# The thesis's claims that hold in fathom, asserted from the metrics fathom
# computes (summary.json) and from the logs, not from pictures:
#   E5: the mean yaw error under the 1 N m disturbance falls as eps_psi grows,
#       and the PID's saturated integral leaves a larger error than any SMC;
#   E6-E8: SMC's max cross-track error after the approach is below PID's, at
#       both speeds, on the lawnmower, the star and the circle;
#   E9: QP allocation with Q1 keeps surge closer to its reference than static.
# Usage: thesis_claims_test.sh FATHOM WORLDS_DIR
set -euo pipefail
fathom=$1
worlds=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
names="e5_disturbance_pid e5_disturbance_smc_eps0p1 e5_disturbance_smc_eps0p9 e5_disturbance_smc_eps5p0
e6_lawnmower_u0p3_smc e6_lawnmower_u0p3_pid e6_lawnmower_u1p0_smc e6_lawnmower_u1p0_pid
e7_star_u0p3_smc e7_star_u0p3_pid e7_star_u1p0_smc e7_star_u1p0_pid
e8_circle_u0p3_smc e8_circle_u0p3_pid e8_circle_u1p0_smc e8_circle_u1p0_pid
e9_saturation_static e9_saturation_qp"
for n in $names; do echo "$n"; done | xargs -P "$(nproc)" -I{} "$fathom" run "$worlds/{}.world" --out "$tmp/{}" --quiet
PY=/usr/bin/python3; [ -x "$PY" ] || PY=python3
"$PY" - "$tmp" <<'PY'
import csv, json, math, sys
runs = sys.argv[1]
fail = []
def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok: fail.append(what)
def metric(run, plugin, name):
    return json.load(open(f"{runs}/{run}/summary.json"))["vehicles"]["rov"]["metrics"][plugin][name]
def rows(run):
    return list(csv.DictReader(open(f"{runs}/{run}/rov.csv")))
def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))
def mean_abs(run, col, ref, t0, t1, angle=False):
    vals = [abs(wrap(float(r[col]) - float(r[ref])) if angle else float(r[col]) - float(r[ref]))
            for r in rows(run) if t0 <= float(r["t"]) < t1]
    return sum(vals) / len(vals)

e5 = {k: mean_abs(f"e5_disturbance_{k}", "yaw", "ref_yaw", 20, 40, True)
      for k in ["smc_eps0p1", "smc_eps0p9", "smc_eps5p0", "pid"]}
check(e5["smc_eps0p1"] > e5["smc_eps0p9"] > e5["smc_eps5p0"],
      "E5 mean disturbed yaw error falls with eps_psi: %.2f > %.2f > %.2f deg" %
      tuple(math.degrees(e5[k]) for k in ["smc_eps0p1", "smc_eps0p9", "smc_eps5p0"]))
check(e5["pid"] > max(e5["smc_eps0p1"], e5["smc_eps0p9"], e5["smc_eps5p0"]),
      "E5 PID leaves the largest disturbed yaw error: %.1f deg" % math.degrees(e5["pid"]))
for exp, plugin in [("e6_lawnmower", "aguiar"), ("e7_star", "aguiar"), ("e8_circle", "romulo")]:
    for u in ["u0p3", "u1p0"]:
        smc = metric(f"{exp}_{u}_smc", plugin, "max_abs_cte_after_approach")
        pid = metric(f"{exp}_{u}_pid", plugin, "max_abs_cte_after_approach")
        check(smc is not None and pid is not None and smc < pid,
              f"{exp} {u}: SMC max |cte| after approach {smc:.3f} m < PID {pid:.3f} m")
st = mean_abs("e9_saturation_static", "u", "ref_u", 15, 75)
qp = mean_abs("e9_saturation_qp", "u", "ref_u", 15, 75)
check(qp < st, f"E9 QP keeps surge closer to its reference: mean |u - u_d| {qp:.3f} vs static {st:.3f} m/s")
sys.exit(1 if fail else 0)
PY
