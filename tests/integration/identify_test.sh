#!/usr/bin/env bash
# `fathom identify` end to end: output files, the estimates against the
# simulation's truth, the URDF copy (values, loads, used by a run), overwrite
# protection, stdout discipline, exit codes and messages on bad input.
# Args (or env, as tests/integration/cli_test.sh): FATHOM (the binary), SRC (source tree).
# Uses only 60 s logs and the decoupled/coupled3 structures (about 15 s in all).
set -euo pipefail
FATHOM=${1:-${FATHOM:-}}
SRC=${2:-${SRC:-}}
if [ -z "$FATHOM" ] || [ -z "$SRC" ]; then
  echo "usage: identify_test.sh FATHOM_BINARY SOURCE_DIR (or env FATHOM, SRC)" >&2
  exit 2
fi
fail=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }
py() { /usr/bin/python3 -c "$@"; }
# Runs fathom with stdout/stderr in $tmp/stdout, $tmp/stderr; the exit code in $rc.
fathom() { rc=0; "$FATHOM" "$@" >"$tmp/stdout" 2>"$tmp/stderr" || rc=$?; }
# Exit 2 with the CLI's error prefix.
bad_input() { [ "$rc" -eq 2 ] && grep -q '^fathom: error:' "$tmp/stderr"; }

model="$SRC/models/bluerov2_heavy/bluerov2_heavy.urdf"

# --- Surge only, decoupled model of u (the true structure for this world).
fathom run "$SRC/worlds/sysid/bluerov_surge.world" --out "$tmp/surge" --duration 60 --quiet
check "surge run exits 0" "[ $rc -eq 0 ] && [ -s $tmp/surge/rov.csv ]"
log="$tmp/surge/rov.csv"
cp "$log" "$tmp/surge_log_copy.csv"

fathom identify "$log" --model "$model" --structure decoupled --dofs u
check "identify exits 0" "[ $rc -eq 0 ]"
check "identify prints the parameter table on stdout" "grep -q '^Xudot ' $tmp/stdout && grep -q '^fit u ' $tmp/stdout"
out="$tmp/surge/identify_decoupled"
for f in identified.json report.md fit.png fit_holdout.png bluerov2_heavy.urdf; do
  check "default --out <log dir>/identify_decoupled has $f" "[ -s $out/$f ]"
done
check "the plots are PNG files" "py '
import sys
for f in sys.argv[1:]:
    assert open(f, \"rb\").read(8) == b\"\\x89PNG\\r\\n\\x1a\\n\", f
' $out/fit.png $out/fit_holdout.png"

# The world simulates the model file itself, so its coefficients are the truth.
check "identified.json: Xudot Xu Xuu with value, std_error, ci95, initial, prior" "py '
import json, math, sys
j = json.load(open(sys.argv[1]))
assert j[\"structure\"] == \"decoupled\" and j[\"dofs\"] == [\"u\"], (j[\"structure\"], j[\"dofs\"])
p = j[\"parameters\"]
assert sorted(p) == [\"Xu\", \"Xudot\", \"Xuu\"], sorted(p)
for name, truth in ((\"Xudot\", -27.08), (\"Xu\", -1.17), (\"Xuu\", -46.27)):
    e = p[name]
    for k in (\"value\", \"std_error\", \"initial\", \"prior\"):
        assert isinstance(e[k], float) and math.isfinite(e[k]), (name, k, e[k])
    v, s, (lo, hi) = e[\"value\"], e[\"std_error\"], e[\"ci95\"]
    assert e[\"prior\"] == truth, (name, e[\"prior\"])
    assert s > 0 and abs(lo - (v - 1.96 * s)) < 1e-9 * abs(v) and abs(hi - (v + 1.96 * s)) < 1e-9 * abs(v), (name, e)
    assert abs(v - truth) < 3 * s, (name, v, s)
    assert e[\"estimated\"] is True, name
assert abs(p[\"Xudot\"][\"value\"] / -27.08 - 1) < 0.01, p[\"Xudot\"][\"value\"]
assert abs(p[\"Xuu\"][\"value\"] / -46.27 - 1) < 0.01, p[\"Xuu\"][\"value\"]
assert p[\"Xu\"][\"value\"] < 0
assert j[\"samples\"][\"used\"] == 3001 and j[\"samples\"][\"held_out\"] == 600, j[\"samples\"]
' $out/identified.json"

# The copy: the identified numbers exactly as in identified.json, nothing else changed.
check "URDF copy holds the identified xDotU, xU, xUabsU; other coefficients unchanged" "py '
import json, sys, xml.etree.ElementTree as ET
j = json.load(open(sys.argv[1]))
def hydro(path):
    for g in ET.parse(path).getroot().iter(\"gazebo\"):
        for pl in g.iter(\"plugin\"):
            if pl.get(\"name\") == \"gz::sim::systems::Hydrodynamics\":
                return {c.tag: c.text.strip() for c in pl}
    raise AssertionError(\"no Hydrodynamics block in \" + path)
src, dst = hydro(sys.argv[2]), hydro(sys.argv[3])
ident = {e[\"gz\"]: e[\"value\"] for e in j[\"parameters\"].values()}
assert sorted(ident) == [\"xDotU\", \"xU\", \"xUabsU\"], sorted(ident)
for gz, v in ident.items():
    assert float(dst[gz]) == v, (gz, dst[gz], v)
    assert float(src[gz]) != v, gz
assert {k: x for k, x in dst.items() if k not in ident} == {k: x for k, x in src.items() if k not in ident}
' $out/identified.json $model $out/bluerov2_heavy.urdf"
check "URDF copy: every relative mesh path resolves from the copy's folder" "py '
import os, sys, xml.etree.ElementTree as ET
d = os.path.dirname(sys.argv[1])
for m in ET.parse(sys.argv[1]).getroot().iter(\"mesh\"):
    f = m.get(\"filename\")
    assert \"://\" in f or os.path.isfile(os.path.join(d, f)), f
' $out/bluerov2_heavy.urdf"
fathom vehicle "$out/bluerov2_heavy.urdf"
check "fathom vehicle loads the copy" "[ $rc -eq 0 ] && grep -q '8 thrusters' $tmp/stdout"

# A run with the copy: at a constant 10 N the surge speed settles where
# 10 = -Xu u - Xuu u^2 with the identified coefficients (not the original's:
# those give a speed 3.7e-4 m/s lower).
cat >"$tmp/tiny.world" <<EOF
<?xml version="1.0"?>
<world name="tiny" seed="1">
  <physics step="0.001" duration="20"/>
  <water density="1000"/>
  <log rate="10"/>
  <vehicle name="rov" model="$out/bluerov2_heavy.urdf" mode="planar">
    <pose xyz="0 0 10" rpy="0 0 0"/>
    <plugin file="scripted_wrench" rate="50" dofs="u v yaw"><constant wrench="10 0 0 0 0 0"/></plugin>
    <plugin file="hydrodynamics"/>
  </vehicle>
</world>
EOF
fathom run "$tmp/tiny.world" --out "$tmp/tiny" --quiet
check "a world using the copy runs" "[ $rc -eq 0 ] && [ -s $tmp/tiny/rov.csv ]"
check "the run uses the identified damping (terminal surge speed)" "py '
import csv, json, math, sys
p = json.load(open(sys.argv[1]))[\"parameters\"]
a, b = -p[\"Xuu\"][\"value\"], -p[\"Xu\"][\"value\"]
u_ss = (-b + math.sqrt(b * b + 40 * a)) / (2 * a)
u = float(list(csv.DictReader(open(sys.argv[2])))[-1][\"u\"])
assert abs(u - u_ss) < 1e-6, (u, u_ss)
' $out/identified.json $tmp/tiny/rov.csv"

# --- Overwrite protection.
fathom identify "$log" --model "$model" --structure decoupled --dofs u --quiet
check "existing output without --force: exit 2 naming --force" "bad_input && grep -q -- '--force' $tmp/stderr"
echo "my notes" >"$out/notes.txt"
fathom identify "$log" --model "$model" --structure decoupled --dofs u --quiet --force
check "--force refuses an identify output holding a file fathom did not write, and keeps it" \
  "bad_input && grep -q 'did not write (notes.txt)' $tmp/stderr && grep -q 'my notes' $out/notes.txt && [ -s $out/identified.json ]"
mv "$out/notes.txt" "$tmp/notes.txt"
fathom identify "$log" --model "$model" --structure decoupled --dofs u --quiet --force
check "--force replaces an earlier identify output" \
  "[ $rc -eq 0 ] && [ -s $out/identified.json ] && [ -s $out/.fathom-run ] && ! ls -d $out.partial-* 2>/dev/null"
fathom identify "$log" --model "$model" --structure decoupled --dofs u --quiet --force --out "$tmp/surge"
check "--force on the run directory holding the log: exit 2" "bad_input && grep -q 'inside it' $tmp/stderr"
check "... and the run directory is left untouched" \
  "cmp -s $log $tmp/surge_log_copy.csv && [ -s $tmp/surge/summary.json ] && [ ! -e $tmp/surge/identified.json ] && [ -d $out ]"
mkdir -p "$tmp/other_run" && cp "$tmp/surge/summary.json" "$tmp/other_run/"
fathom identify "$log" --model "$model" --structure decoupled --dofs u --quiet --force --out "$tmp/other_run"
check "--force on a folder fathom did not make (a copied summary.json): exit 2, kept" \
  "bad_input && grep -q 'fathom did not make it' $tmp/stderr && [ -s $tmp/other_run/summary.json ]"
cp -r "$tmp/surge" "$tmp/surge_copy"
fathom identify "$log" --model "$model" --structure decoupled --dofs u --quiet --force --out "$tmp/surge_copy"
check "--force on the output of fathom run: exit 2, kept" \
  "bad_input && grep -q 'output of .fathom run.' $tmp/stderr && [ -s $tmp/surge_copy/summary.json ]"
# Refining from the previous copy: the model lies inside --out.
cp "$out/bluerov2_heavy.urdf" "$tmp/model_copy.urdf"
fathom identify "$log" --model "$out/bluerov2_heavy.urdf" --structure decoupled --dofs u --quiet --force --out "$out"
check "--model inside --out with --force: exit 2, the model kept" \
  "bad_input && grep -q 'inside it' $tmp/stderr && cmp -s $out/bluerov2_heavy.urdf $tmp/model_copy.urdf"

# --- --quiet, and a renamed column mapped back with --map.
py '
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
keep = [i for i, c in enumerate(rows[0]) if c != "u"]
rows[0] = ["dvl_u" if c == "u_meas" else c for c in rows[0]]
with open(sys.argv[2], "w", newline="") as f:
    csv.writer(f, lineterminator="\n").writerows([[r[i] for i in keep] for r in rows])
' "$log" "$tmp/renamed.csv"
fathom identify "$tmp/renamed.csv" --model "$model" --structure decoupled --dofs u --out "$tmp/r0" --quiet
check "renamed u column without --map: exit 2 naming 'u' and --map" \
  "bad_input && grep -q \"no column 'u'\" $tmp/stderr && grep -q -- '--map u=' $tmp/stderr && [ ! -e $tmp/r0 ]"
fathom identify "$tmp/renamed.csv" --model "$model" --structure decoupled --dofs u --out "$tmp/r1" \
  --map u=dvl_u --quiet --no-plots
check "--map u=dvl_u works" "[ $rc -eq 0 ] && [ -s $tmp/r1/identified.json ] && grep -q 'u=\`dvl_u\`' $tmp/r1/report.md"
check "--quiet prints nothing on stdout" "[ ! -s $tmp/stdout ]"
check "--no-plots writes no PNG" "[ ! -e $tmp/r1/fit.png ] && [ ! -e $tmp/r1/fit_holdout.png ]"
check "mapped log gives the same estimates as the original" "py '
import json, sys
a, b = (json.load(open(f))[\"parameters\"] for f in sys.argv[1:])
assert all(a[k][\"value\"] == b[k][\"value\"] for k in a), (a, b)
' $out/identified.json $tmp/r1/identified.json"

# --- Coupled 3-DOF: the default structure, the default output folder.
fathom run "$SRC/worlds/sysid/bluerov_coupled3.world" --out "$tmp/c3" --duration 60 --quiet
check "coupled3 run exits 0" "[ $rc -eq 0 ]"
fathom identify "$tmp/c3/rov.csv" --model "$model" --quiet
check "coupled3 is the default structure (<log dir>/identify_coupled3)" \
  "[ $rc -eq 0 ] && [ -s $tmp/c3/identify_coupled3/identified.json ] && [ -s $tmp/c3/identify_coupled3/bluerov2_heavy.urdf ]"
check "coupled3: u v r, 9 parameters, well-excited ones near the truth" "py '
import json, sys
j = json.load(open(sys.argv[1]))
assert j[\"structure\"] == \"coupled3\" and j[\"dofs\"] == [\"u\", \"v\", \"r\"], (j[\"structure\"], j[\"dofs\"])
p = j[\"parameters\"]
assert sorted(p) == sorted(\"Xudot Yvdot Nrdot Xu Yv Nr Xuu Yvv Nrr\".split()), sorted(p)
for name, truth in ((\"Xudot\", -27.08), (\"Yvdot\", -25.95), (\"Nrdot\", -1.0), (\"Nr\", -0.5), (\"Yvv\", -46.27), (\"Nrr\", -1.0)):
    v, s = p[name][\"value\"], p[name][\"std_error\"]
    assert abs(v - truth) < 3 * s and abs(v / truth - 1) < 0.03, (name, v, s)
' $tmp/c3/identify_coupled3/identified.json"

# --- Bad input: exit 2, "fathom: error:", a message saying what is wrong, nothing written.
fathom identify "$log" --structure decoupled --dofs u --out "$tmp/e1"
check "missing --model: exit 2" "bad_input && grep -q -- '--model' $tmp/stderr && [ ! -e $tmp/e1 ]"
fathom identify "$log" --model "$model" --structure bogus --out "$tmp/e2"
check "--structure bogus: exit 2 with the accepted names" \
  "bad_input && grep -q bogus $tmp/stderr && grep -q decoupled $tmp/stderr && grep -q coupled3 $tmp/stderr && grep -q fossen6 $tmp/stderr"
fathom identify "$log" --model "$model" --structure coupled3 --dofs u,w --out "$tmp/e3"
check "--dofs u,w with coupled3: exit 2" "bad_input && grep -q 'u,v,r' $tmp/stderr && [ ! -e $tmp/e3 ]"

py '
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
keep = [i for i, c in enumerate(rows[0]) if c not in ("v", "v_meas")]
with open(sys.argv[2], "w", newline="") as f:
    csv.writer(f, lineterminator="\n").writerows([[r[i] for i in keep] for r in rows])
' "$tmp/c3/rov.csv" "$tmp/no_v.csv"
fathom identify "$tmp/no_v.csv" --model "$model" --structure coupled3 --out "$tmp/e4"
check "log without a 'v' column: exit 2 naming it" "bad_input && grep -q \"no column 'v'\" $tmp/stderr && [ ! -e $tmp/e4 ]"
fathom identify "$tmp/c3/rov.csv" --model "$model" --structure coupled3 --map v=nope --out "$tmp/e5"
check "--map v=nope: exit 2 naming the column" "bad_input && grep -q \"no column 'nope'\" $tmp/stderr && [ ! -e $tmp/e5 ]"

head -n 11 "$log" >"$tmp/short.csv"
fathom identify "$tmp/short.csv" --model "$model" --structure decoupled --dofs u --out "$tmp/e6"
check "10-row log: exit 2, too short" "bad_input && grep -q 'too short' $tmp/stderr && [ ! -e $tmp/e6 ]"

py '
import sys
cols = "t u v w p q r roll pitch tau_X tau_Y tau_Z tau_K tau_M tau_N".split()
with open(sys.argv[1], "w") as f:
    f.write(",".join(cols) + "\n")
    for k in range(3001):
        f.write(",".join([repr(k / 50)] + ["0"] * (len(cols) - 1)) + "\n")
' "$tmp/still.csv"
fathom identify "$tmp/still.csv" --model "$model" --structure decoupled --dofs u --out "$tmp/e7"
check "a vehicle that never moves: exit 2, nothing to identify" \
  "bad_input && grep -q 'nothing to identify' $tmp/stderr && grep -q 'excited' $tmp/stderr && [ ! -e $tmp/e7 ]"
fathom identify "$tmp/still.csv" --model "$model" --structure coupled3 --out "$tmp/e8"
check "... also coupled3, naming u, v and r" \
  "bad_input && grep -q 'nothing to identify' $tmp/stderr && grep -q 'u (std 0' $tmp/stderr && grep -q 'r (std 0' $tmp/stderr"

exit $fail
