#!/usr/bin/env bash
# fathom sweep's speed (issue 14, docs/sweeps.md "Speed"); every ratio is
# against a baseline measured in the same run:
#   1. 40 thesis missions (E6 lawnmower, improved SMC, 40 Latin-hypercube draws
#      of its model error) with -j2 against -j1: the speed-up.
#   2. fathom's own overhead per run of a 60 s world (worlds/default.world,
#      10 replicates, -j1): (plan + run + collect wall time - the runs'
#      simulation wall time from their summary.json) / runs, against a run's
#      simulation wall time.
#   3. Slurm's overhead per array task: tests/integration/sweep_slurm_test.py
#      --bench 10 (a single-node Slurm of its own; needs slurm-wlm and munge).
# Usage: bench/sweep_bench.sh [--no-slurm]     FATHOM=path/to/fathom (default build/bin/fathom)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FATHOM="${FATHOM:-$ROOT/build/bin/fathom}"
PY=/usr/bin/python3
TMP="$(mktemp -d /tmp/fathom_sweep_bench.XXXXXX)"
trap 'rm -rf "$TMP"' EXIT
now() { date +%s.%N; }
sim_wall() {  # the sum of the runs' simulation wall seconds (summary.json)
  "$PY" -c 'import json, sys, glob
print(sum(json.load(open(p))["wall_seconds"] for p in glob.glob(sys.argv[1] + "/runs/*/summary.json")))' "$1"
}
echo "machine: $(nproc) CPUs, load average $(cut -d' ' -f1-3 /proc/loadavg)"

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

cat >"$TMP/default.sweep" <<XML
<sweep name="default60" world="$ROOT/worlds/default.world">
  <replicates count="10" first_seed="1"/>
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
sim=$(sim_wall "$TMP/d")
"$PY" -c "
plan, run, collect, sim, n = $t1 - $t0, $t2 - $t1, $t3 - $t2, $sim, 10
over = (plan + run + collect - sim) / n
print(f'2. 60 s world (worlds/default.world), 10 runs -j1: plan {plan:.3f} s, run {run:.2f} s, collect {collect:.3f} s; '
      f'simulation {sim / n:.3f} s per run; fathom sweep overhead {over * 1000:.0f} ms per run = {100 * over / (sim / n):.1f} % of a run')"

if [ "${1:-}" != "--no-slurm" ]; then
  "$PY" "$ROOT/tests/integration/sweep_slurm_test.py" "$FATHOM" "$ROOT" --bench 10 | grep -E "slurm bench|FAIL" | sed 's/^/3. /'
fi
