#!/usr/bin/env bash
# fathom sweep's speed (issue 14, docs/sweeps.md "Speed"); every ratio is
# against a baseline measured in the same run:
#   1. 40 thesis missions (E6 lawnmower, improved SMC, 40 Latin-hypercube draws
#      of its model error) with -j2 against -j1: the speed-up.
#   2. fathom's own overhead per run of a 60 s world (worlds/default.world,
#      N60 = 20 replicates, -j1): (plan + run + collect wall time - the runs'
#      simulation wall time from their summary.json) / runs, against a run's
#      simulation wall time.
#   3. Slurm's overhead per array task: tests/integration/sweep_slurm_test.py
#      --bench 10 (a single-node Slurm of its own; needs slurm-wlm and munge).
# Usage: bench/sweep_bench.sh     FATHOM=path/to/fathom (default build/bin/fathom),
#        PARTS="1 2 3" (which measurements), N60=20 (runs of the 60 s world)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FATHOM="${FATHOM:-$ROOT/build/bin/fathom}"
PY=/usr/bin/python3
TMP="$(mktemp -d /tmp/fathom_sweep_bench.XXXXXX)"
trap 'rm -rf "$TMP"' EXIT
now() { date +%s.%N; }
N60="${N60:-20}"  # runs of the 60 s world
echo "machine: $(nproc) CPUs, load average $(cut -d' ' -f1-3 /proc/loadavg)"

want() { [[ " ${PARTS:-1 2 3} " == *" $1 "* ]]; }

if want 1; then
cat >"$TMP/missions.sweep" <<XML
<sweep name="missions" world="$ROOT/worlds/thesis/e6_lawnmower_u1p0_smc.world">
  <design type="lhs" samples="40" seed="1"/>
  <parameter path="vehicle[rov].plugin[smc_improved].model_error" uniform="0.75 1.25"/>
</sweep>
XML
for j in 1 2; do
  "$FATHOM" sweep plan "$TMP/missions.sweep" --out "$TMP/j$j" 2>/dev/null
  t0=$(now)
  "$FATHOM" sweep run "$TMP/j$j" -j $j --quiet
  t1=$(now)
  eval "t_j$j=$("$PY" -c "print($t1 - $t0)")"
done
"$PY" -c "print(f'1. 40 thesis missions (E6 lawnmower, 139 s each): -j1 {$t_j1:.2f} s, -j2 {$t_j2:.2f} s: speed-up {$t_j1 / $t_j2:.2f}x')"
cmp -s <(cut -d, -f1-2 "$TMP/j1/plan.csv") <(cut -d, -f1-2 "$TMP/j2/plan.csv")
for id in 0000 0017 0039; do cmp -s "$TMP/j1/runs/$id/rov.csv" "$TMP/j2/runs/$id/rov.csv" || { echo "runs differ between -j1 and -j2" >&2; exit 1; }; done
fi

if want 2; then
cat >"$TMP/default.sweep" <<XML
<sweep name="default60" world="$ROOT/worlds/default.world">
  <replicates count="$N60" first_seed="1"/>
  <metric name="x" path="vehicles.rov.final_state.x"/>
</sweep>
XML
t0=$(now)
"$FATHOM" sweep plan "$TMP/default.sweep" --out "$TMP/d" 2>/dev/null
t1=$(now)
"$FATHOM" sweep run "$TMP/d" -j 1 --quiet
t2=$(now)
"$FATHOM" sweep collect "$TMP/d" 2>/dev/null
t3=$(now)
"$PY" - "$TMP/d" <<PYEOF
import glob, json, sys
d = sys.argv[1]
plan, run, collect, n = $t1 - $t0, $t2 - $t1, $t3 - $t2, $N60
sim = sum(json.load(open(p))["wall_seconds"] for p in glob.glob(d + "/runs/*/summary.json"))
child = sum(json.load(open(p))["wall_seconds"] for p in glob.glob(d + "/status/*.json"))
over = (plan + run + collect - sim) / n
print(f"2. 60 s world (worlds/default.world), {n} runs -j1: simulation {sim / n * 1000:.0f} ms per run (summary.json); "
      f"fathom sweep overhead {over * 1000:.0f} ms per run = {100 * over / (sim / n):.1f} % of it: "
      f"plan {plan * 1000 / n:.0f}, each run's child before and after its simulation (fork, world load and compile, "
      f"summary, rename, status) {(child - sim) * 1000 / n:.0f}, the runner {(run - child) * 1000 / n:.0f}, "
      f"collect {collect * 1000 / n:.0f} ms per run")
PYEOF
fi

if want 3; then
  "$PY" "$ROOT/tests/integration/sweep_slurm_test.py" "$FATHOM" "$ROOT" --bench 10 | grep -E "slurm bench|FAIL" | sed 's/^/3. /'
fi
