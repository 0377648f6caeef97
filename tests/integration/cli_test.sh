#!/usr/bin/env bash
# The fathom CLI end to end: output files, stdout discipline, exit codes,
# overwrite protection, --set/--duration/--seed, determinism.
# Env: FATHOM (the binary), SRC (source tree).
set -u
fail=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }

world="$SRC/worlds/default.world"

"$FATHOM" run "$world" --out "$tmp/a" --duration 2 --quiet >"$tmp/stdout" 2>"$tmp/stderr"; rc=$?
check "run exits 0" "[ $rc -eq 0 ]"
check "run prints nothing on stdout" "[ ! -s $tmp/stdout ]"
check "--quiet prints nothing on stderr" "[ ! -s $tmp/stderr ]"
check "vehicle csv written" "[ -s $tmp/a/rov.csv ]"
check "csv header" "head -1 $tmp/a/rov.csv | grep -q '^t,x,y,z,roll,pitch,yaw,u,v,w,p,q,r,tau_X,tau_Y,tau_Z,tau_K,tau_M,tau_N'"
check "csv rows at the log rate (2 s x 20 Hz + 1)" "[ \$(tail -n +2 $tmp/a/rov.csv | wc -l) -eq 41 ]"
check "summary.json written" "[ -s $tmp/a/summary.json ]"
for key in world_file seed simulated_seconds wall_seconds physics_steps real_time_factor fathom_version vehicles; do
  check "summary has $key" "grep -q '\"$key\"' $tmp/a/summary.json"
done
check "summary counts 2000 steps" "grep -q '\"physics_steps\": 2000' $tmp/a/summary.json"

"$FATHOM" run "$world" --out "$tmp/a" --duration 2 --quiet 2>"$tmp/stderr"; rc=$?
check "refuses to overwrite (exit 2)" "[ $rc -eq 2 ] && grep -q -- '--force' $tmp/stderr"
"$FATHOM" run "$world" --out "$tmp/a" --duration 2 --quiet --force; rc=$?
check "--force replaces" "[ $rc -eq 0 ]"
mkdir -p "$tmp/precious" && echo keep >"$tmp/precious/notes.txt"
"$FATHOM" run "$world" --out "$tmp/precious" --duration 1 --quiet --force 2>"$tmp/stderr"; rc=$?
check "--force never replaces a folder that is not a run" "[ $rc -eq 2 ] && [ -f $tmp/precious/notes.txt ]"

"$FATHOM" run "$world" --out "$tmp/b" --duration 2 --quiet
check "same world and seed: identical CSV bytes" "cmp -s $tmp/a/rov.csv $tmp/b/rov.csv"

"$FATHOM" run "$world" --out "$tmp/c" --quiet --set physics.duration=1 --set "vehicle[rov].pose.xyz=0 0 5"
check "--set overrides duration and pose" "[ \$(tail -n +2 $tmp/c/rov.csv | wc -l) -eq 21 ] && sed -n 2p $tmp/c/rov.csv | grep -q '^0,0,0,5,'"

"$FATHOM" run "$SRC/tests/data/bad_element.world" --out "$tmp/d" 2>"$tmp/stderr"; rc=$?
check "bad world: exit 2" "[ $rc -eq 2 ]"
check "bad world: file, line and suggestion" "grep -q 'bad_element.world:3:.*phyics.*did you mean .physics.' $tmp/stderr"
check "bad world: no run directory created" "[ ! -e $tmp/d ]"

"$FATHOM" run "$tmp/missing.world" 2>"$tmp/stderr"; rc=$?
check "missing world: exit 2" "[ $rc -eq 2 ] && grep -q 'missing.world' $tmp/stderr"
"$FATHOM" run "$world" --durration 3 2>"$tmp/stderr"; rc=$?
check "unknown option: exit 2 with suggestion" "[ $rc -eq 2 ] && grep -q 'did you mean .--duration.' $tmp/stderr"
"$FATHOM" run "$world" --duration -1 2>"$tmp/stderr"; rc=$?
check "negative duration: exit 2" "[ $rc -eq 2 ]"
"$FATHOM" run "$world" --set physics.stepp=0.01 --out "$tmp/e" 2>"$tmp/stderr"; rc=$?
check "--set of an unknown attribute: exit 2" "[ $rc -eq 2 ] && grep -q 'stepp' $tmp/stderr"

"$FATHOM" run "$SRC/tests/data/diverge.world" --out "$tmp/f" --quiet 2>"$tmp/stderr"; rc=$?
check "divergence: exit 3" "[ $rc -eq 3 ]"
check "divergence: says vehicle, quantity, time" "grep -q \"vehicle 'rocket'.*|u|.*t=0.116\" $tmp/stderr"
check "divergence: partial log kept" "[ \$(tail -n +2 $tmp/f/rocket.csv | wc -l) -ge 3 ]"
check "divergence: summary says diverged" "grep -q '\"status\": \"diverged\"' $tmp/f/summary.json"

"$FATHOM" plugins >"$tmp/plugins" 2>&1; rc=$?
check "plugins lists scripted_wrench with its parameters" "[ $rc -eq 0 ] && grep -q '^scripted_wrench  (controller' $tmp/plugins && grep -q 'constant.wrench' $tmp/plugins"

exit $fail
