#!/usr/bin/env bash
# fathom sweep's speed (issue 14, docs/sweeps.md "Speed"); every ratio is
# against a baseline measured in the same run:
#   1. 40 thesis missions (E6 lawnmower, improved SMC, 40 Latin-hypercube draws
#      of its model error) with -j2 against -j1: the speed-up.
#   2. fathom's own overhead per run of a 60 s world (worlds/default.world,
#      N60 = 100 replicates, -j1), in CPU: N full runs against N runs of 1 ms
#      and one run of 1 ms (the sweep's start), plan and collect; and in wall
#      time against the runs' simulation wall time from their summary.json.
#   3. Slurm's overhead per array task: tests/integration/sweep_slurm_test.py
#      --bench 10 (a single-node Slurm of its own; needs slurm-wlm and munge).
#   4. the runner's own concurrency whatever the machine's load: 20 runs that
#      sleep 0.25 s of wall time each, -j1 against -j2 and -j4.
# Usage: bench/sweep_bench.sh     FATHOM=path/to/fathom (default build/bin/fathom),
#        PARTS="1 2 3 4" (which measurements), N60=100 (runs of the 60 s world)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FATHOM="${FATHOM:-$ROOT/build/bin/fathom}"
PY=/usr/bin/python3
TMP="$(mktemp -d /tmp/fathom_sweep_bench.XXXXXX)"
trap 'rm -rf "$TMP"' EXIT
N60="${N60:-100}"  # runs of the 60 s world
echo "machine: $(nproc) CPUs, load average $(cut -d' ' -f1-3 /proc/loadavg)"

want() { [[ " ${PARTS:-1 2 3 4} " == *" $1 "* ]]; }

if want 1; then
cat >"$TMP/missions.sweep" <<XML
<sweep name="missions" world="$ROOT/worlds/thesis/e6_lawnmower_u1p0_smc.world">
  <design type="lhs" samples="40" seed="1"/>
  <parameter path="vehicle[rov].plugin[smc_improved].model_error" uniform="0.75 1.25"/>
</sweep>
XML
# CPU / wall of each: about 1 for -j1 and 2 for -j2 when the machine is the
# sweep's; less when other processes take CPU (then the ratio says so).
for j in 1 2; do
  "$FATHOM" sweep plan "$TMP/missions.sweep" --out "$TMP/j$j" 2>/dev/null
  load=$(cut -d' ' -f1 /proc/loadavg)
  /usr/bin/time -f "%e %U %S" -o "$TMP/time_j$j" "$FATHOM" sweep run "$TMP/j$j" -j $j --quiet
  read -r w u sy <"$TMP/time_j$j"
  eval "t_j$j=$w c_j$j=$("$PY" -c "print($u + $sy)") l_j$j=$load"
done
"$PY" -c "print(f'1. 40 thesis missions (E6 lawnmower, 139 s each): -j1 {$t_j1:.2f} s (CPU/wall {$c_j1 / $t_j1:.2f}, load {$l_j1}), '
             f'-j2 {$t_j2:.2f} s (CPU/wall {$c_j2 / $t_j2:.2f}, load {$l_j2}): speed-up {$t_j1 / $t_j2:.2f}x')"
cmp -s <(cut -d, -f1-2 "$TMP/j1/plan.csv") <(cut -d, -f1-2 "$TMP/j2/plan.csv")
for id in 0000 0017 0039; do cmp -s "$TMP/j1/runs/$id/rov.csv" "$TMP/j2/runs/$id/rov.csv" || { echo "runs differ between -j1 and -j2" >&2; exit 1; }; done
fi

if want 2; then
# The same N60 runs of the 60 s world, full length and 1 ms long (everything of
# a run but its simulation), and one 1 ms run (the sweep's own start). CPU
# (user + sys of the sweep and its workers, /usr/bin/time) does not depend on
# what else the machine runs; wall does.
for kind in full zero one; do
  n=$N60 set=""
  [[ $kind != full ]] && set='<set path="physics.duration" value="0.001"/>'
  [[ $kind == one ]] && n=1
  cat >"$TMP/$kind.sweep" <<XML
<sweep name="default60_$kind" world="$ROOT/worlds/default.world">
  $set
  <replicates count="$n" first_seed="1"/>
  <metric name="x" path="vehicles.rov.final_state.x"/>
</sweep>
XML
done
cpu() { /usr/bin/time -f "%e %U %S" -o "$TMP/time" "$@" && awk '{printf "%s %.3f\n", $1, $2 + $3}' "$TMP/time"; }
read -r w_plan c_plan < <(cpu "$FATHOM" sweep plan "$TMP/full.sweep" --out "$TMP/full" 2>/dev/null)
read -r w_full c_full < <(cpu "$FATHOM" sweep run "$TMP/full" -j 1 --quiet)
read -r w_coll c_coll < <(cpu "$FATHOM" sweep collect "$TMP/full" 2>/dev/null)
"$FATHOM" sweep plan "$TMP/zero.sweep" --out "$TMP/zero" 2>/dev/null
"$FATHOM" sweep plan "$TMP/one.sweep" --out "$TMP/one" 2>/dev/null
read -r w_zero c_zero < <(cpu "$FATHOM" sweep run "$TMP/zero" -j 1 --quiet)
read -r w_one c_one < <(cpu "$FATHOM" sweep run "$TMP/one" -j 1 --quiet)
"$PY" - "$TMP/full" <<PYEOF
import glob, json, sys
d = sys.argv[1]
n = $N60
sim_wall = sum(json.load(open(p))["wall_seconds"] for p in glob.glob(d + "/runs/*/summary.json")) / n
sim_cpu = ($c_full - $c_zero) / n             # a run's simulation
per_run = ($c_zero - $c_one) / (n - 1)        # a run's everything else, in a warm worker
start = $c_one - per_run                      # the sweep's start (exec, plugins, the first worker)
plan, collect = $c_plan / n, $c_coll / n
total = per_run + (start + $c_plan + $c_coll) / n
print(f"2. 60 s world (worlds/default.world), {n} runs -j1, CPU (user+sys, /usr/bin/time): simulation "
      f"{sim_cpu * 1000:.1f} ms per run; fathom's own cost per run {per_run * 1000:.2f} ms = "
      f"{100 * per_run / sim_cpu:.1f} % (world load, compile, logs, summary, status, in the worker); "
      f"once per sweep: start {start * 1000:.0f} ms, plan {$c_plan * 1000:.0f} ms, collect {$c_coll * 1000:.0f} ms; "
      f"all of it over {n} runs: {total * 1000:.2f} ms per run = {100 * total / sim_cpu:.1f} %")
print(f"   wall: run -j1 {$w_full:.2f} s, the runs' simulation {sim_wall * n:.2f} s (summary.json): "
      f"{($w_full - sim_wall * n) * 1000 / n:.1f} ms per run = {100 * ($w_full - sim_wall * n) / (sim_wall * n):.1f} %; "
      f"with plan and collect {($w_plan + $w_full + $w_coll - sim_wall * n) * 1000 / n:.1f} ms per run = "
      f"{100 * ($w_plan + $w_full + $w_coll - sim_wall * n) / (sim_wall * n):.1f} %")
PYEOF
fi

if want 4; then
# The runner's own concurrency, apart from how much CPU the machine gives: 20
# runs that each sleep 0.25 s of wall time in a plugin (the test plugin
# fathom_test_misbehave, mode="sleep") and simulate 0.1 s.
MB="$(dirname "$FATHOM")/../test_plugins/fathom_test_misbehave.so"
sed -e "s#../../models/#$ROOT/models/#" \
    -e "s#<plugin file=\"restoring\"/>#<plugin file=\"restoring\"/><plugin file=\"$MB\" name=\"mb\" mode=\"sleep\" at=\"0.05\" seconds=\"0.25\"/>#" \
    "$ROOT/tests/data/sweep_tiny.world" >"$TMP/sleep.world"
cat >"$TMP/sleep.sweep" <<XML
<sweep name="sleep" world="$TMP/sleep.world">
  <set path="physics.duration" value="0.1"/>
  <replicates count="20" first_seed="1"/>
</sweep>
XML
for j in 1 2 4; do
  "$FATHOM" sweep plan "$TMP/sleep.sweep" --out "$TMP/s$j" 2>/dev/null
  /usr/bin/time -f "%e" -o "$TMP/time_s$j" "$FATHOM" sweep run "$TMP/s$j" -j $j --quiet
  eval "s_j$j=$(cat "$TMP/time_s$j")"
done
"$PY" -c "print(f'4. the runner alone: 20 runs that sleep 0.25 s each: -j1 {$s_j1:.2f} s, -j2 {$s_j2:.2f} s ({$s_j1 / $s_j2:.2f}x), -j4 {$s_j4:.2f} s ({$s_j1 / $s_j4:.2f}x)')"
fi

if want 3; then
  "$PY" "$ROOT/tests/integration/sweep_slurm_test.py" "$FATHOM" "$ROOT" --bench 10 | grep -E "slurm bench|FAIL" | sed 's/^/3. /'
fi
