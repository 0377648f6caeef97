#!/usr/bin/env bash
# fathom sweep's speed (issue 14, docs/sweeps.md "Speed"); every ratio is
# against a baseline measured in the same run:
#   1. 40 thesis missions (E6 lawnmower, improved SMC, 40 Latin-hypercube draws
#      of its model error) with -j2 against -j1: the speed-up.
#   2. fathom's own overhead per run of a 60 s world (worlds/default.world,
#      sweeps of N = 10, 40, 100 replicates, -j1), in CPU: N full runs against
#      N runs of 1 ms and one run of 1 ms (the sweep's start), plan and
#      collect; and in wall time against the runs' simulation wall time from
#      their summary.json.
#   3. Slurm's overhead per array task: tests/integration/sweep_slurm_test.py
#      --bench 10 (a single-node Slurm of its own; needs slurm-wlm and munge).
#   4. the runner's own concurrency whatever the machine's load: 20 runs that
#      sleep 0.25 s of wall time each, -j1 against -j2 and -j4.
# Usage: bench/sweep_bench.sh     FATHOM=path/to/fathom (default build/bin/fathom),
#        PARTS="1 2 3 4" (which measurements), N60="10 40 100" (sweep sizes of the 60 s world)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FATHOM="${FATHOM:-$ROOT/build/bin/fathom}"
PY=/usr/bin/python3
TMP="$(mktemp -d /tmp/fathom_sweep_bench.XXXXXX)"
trap 'rm -rf "$TMP"' EXIT
N60="${N60:-10 40 100}"  # sweep sizes (runs) of the 60 s world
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
# For each N in N60: the same N runs of the 60 s world, full length and 1 ms
# long (everything of a run but its simulation), and one 1 ms run (the sweep's
# own start), with plan and collect. CPU (user + sys of the command and all its
# children, from wait4's rusage: microseconds, where /usr/bin/time rounds to
# 10 ms) does not depend on what else the machine runs; wall does.
cpu() {  # prints "wall cpu" (s) of the command
  "$PY" -c '
import os, sys, time
t = time.monotonic(); pid = os.fork()
if pid == 0:
    os.execv(sys.argv[1], sys.argv[1:])
_, status, ru = os.wait4(pid, 0)
w = time.monotonic() - t
if not os.WIFEXITED(status) or os.WEXITSTATUS(status): sys.exit(f"failed: {sys.argv[1:]}")
print(f"{w:.4f} {ru.ru_utime + ru.ru_stime:.4f}")' "$@"
}
sweep_file() {  # KIND N: full or 1 ms runs of the default world, N replicates
  local set=""
  [[ $1 != full ]] && set='<set path="physics.duration" value="0.001"/>'
  cat >"$TMP/$1$2.sweep" <<XML
<sweep name="default60_$1" world="$ROOT/worlds/default.world">
  $set
  <replicates count="$2" first_seed="1"/>
  <metric name="x" path="vehicles.rov.final_state.x"/>
</sweep>
XML
}
sweep_file zero 1
"$FATHOM" sweep plan "$TMP/zero1.sweep" --out "$TMP/one" 2>/dev/null
read -r w_one c_one < <(cpu "$FATHOM" sweep run "$TMP/one" -j 1 --quiet)
echo "2. 60 s world (worlds/default.world), -j1; CPU = user+sys of the command and its workers (wait4); one sweep of one 1 ms run: ${c_one}s CPU"
for n in $N60; do
  sweep_file full "$n"; sweep_file zero "$n"
  read -r w_plan c_plan < <(cpu "$FATHOM" sweep plan "$TMP/full$n.sweep" --out "$TMP/full$n" 2>/dev/null)
  read -r w_full c_full < <(cpu "$FATHOM" sweep run "$TMP/full$n" -j 1 --quiet)
  read -r w_coll c_coll < <(cpu "$FATHOM" sweep collect "$TMP/full$n" 2>/dev/null)
  "$FATHOM" sweep plan "$TMP/zero$n.sweep" --out "$TMP/zero$n" 2>/dev/null
  read -r w_zero c_zero < <(cpu "$FATHOM" sweep run "$TMP/zero$n" -j 1 --quiet)
  "$PY" - "$TMP/full$n" <<PYEOF
import glob, json, sys
d = sys.argv[1]
n = $n
sim_wall = sum(json.load(open(p))["wall_seconds"] for p in glob.glob(d + "/runs/*/summary.json"))
sim_cpu = ($c_full - $c_zero) / n                         # a run's simulation
per_run = ($c_zero - $c_one) / (n - 1) if n > 1 else 0.0  # a run's everything else, in a warm worker
start = $c_one - per_run                                  # the sweep's start (exec, plugins, the first worker)
own = $c_plan + $c_zero + $c_coll                         # plan, run and collect of N runs, minus their simulation
wall_own = $w_plan + $w_full + $w_coll - sim_wall
print(f"   N = {n:3d}: simulation {sim_cpu * 1000:.1f} ms CPU per run; fathom's own per run {per_run * 1000:.2f} ms = "
      f"{100 * per_run / sim_cpu:.1f} %; once per sweep: start {start * 1000:.0f}, plan {$c_plan * 1000:.0f}, "
      f"collect {$c_coll * 1000:.0f} ms; all of it (plan + run + collect): CPU {own * 1000 / n:.2f} ms per run = "
      f"{100 * own / (n * sim_cpu):.1f} %, wall {wall_own * 1000 / n:.1f} ms per run = {100 * wall_own / sim_wall:.1f} % "
      f"(run only {100 * ($w_full - sim_wall) / sim_wall:.1f} %; load {open('/proc/loadavg').read().split()[0]})")
PYEOF
done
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
