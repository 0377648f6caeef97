#!/usr/bin/env bash
# Bad inputs through the CLI (issues 17 and 19): special files (FIFOs,
# /dev/zero, directories, oversized files) as worlds, models, meshes, CSV
# schedules and identify logs; empty paths and symbolic-link loops; a URDF
# element urdfdom drops; vehicles overlapping at the start; an initial velocity
# beyond the sanity bound; a rate on the thrusters plugin; hexadecimal floats;
# `fathom plugins ""`; '--' in an XML comment; a run of too many steps.
# Each: the exit code (2, bad input), the message, and no run directory.
# Every command runs under `timeout`, so a FIFO that blocks fails the test
# instead of hanging it (exit 124).
# Env: FATHOM (the binary), SRC (source tree).
set -u
fail=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }
# run NAME ARGS...: fathom ARGS with a 20 s limit; stderr in $tmp/NAME.err, exit code in $rc.
run() {
  local name=$1
  shift
  timeout 20 "$FATHOM" "$@" >"$tmp/$name.out" 2>"$tmp/$name.err"
  rc=$?
}
has() { grep -qF -- "$2" "$tmp/$1.err" || { echo "  stderr of $1:"; sed 's/^/    /' "$tmp/$1.err"; return 1; }; }

model="$SRC/models/bluerov2_heavy/bluerov2_heavy.urdf"
rov() {  # a world with one BlueROV2 Heavy and $1 inside <vehicle>, physics $2
  cat <<EOF
<world name="w">
  <physics step="0.001" duration="0.1"$2/>
  <vehicle name="rov" model="$model">
$1
  </vehicle>
</world>
EOF
}

# --- Special files as inputs.
mkfifo "$tmp/fifo.world"
run fifo_world run "$tmp/fifo.world" --out "$tmp/o1"
check "FIFO world: exit 2 at once, named, no run dir" \
  "[ $rc -eq 2 ] && has fifo_world '$tmp/fifo.world: is a FIFO (named pipe); a world file must be a regular file of at most 16 MiB' && [ ! -e $tmp/o1 ]"
run zero_world run /dev/zero --out "$tmp/o2"
check "/dev/zero world: exit 2" \
  "[ $rc -eq 2 ] && has zero_world '/dev/zero: is a character device; a world file must be a regular file of at most 16 MiB'"
run dir_world run "$tmp" --out "$tmp/o3"
check "directory as world: exit 2" "[ $rc -eq 2 ] && has dir_world 'is a directory; a world file must be'"
truncate -s 17M "$tmp/big.world"
run big_world run "$tmp/big.world" --out "$tmp/o4"
check "17 MiB world: exit 2" "[ $rc -eq 2 ] && has big_world 'big.world: is 17 MiB; a world file must be a regular file of at most 16 MiB'"

mkfifo "$tmp/wrench.csv"
rov '<plugin file="scripted_wrench"><csv file="wrench.csv"/></plugin>' "" >"$tmp/csv.world"
run fifo_csv run "$tmp/csv.world" --out "$tmp/o5"
check "FIFO CSV schedule: exit 2 at once, named" \
  "[ $rc -eq 2 ] && has fifo_csv '$tmp/wrench.csv: is a FIFO (named pipe); a wrench file must be a regular file of at most 256 MiB' && [ ! -e $tmp/o5 ]"
ln -s /dev/zero "$tmp/zero.csv"
rov '<plugin file="scripted_wrench"><csv file="zero.csv"/></plugin>' "" >"$tmp/zero.world"
run zero_csv run "$tmp/zero.world" --out "$tmp/o6"
check "/dev/zero CSV schedule (via a link): exit 2" "[ $rc -eq 2 ] && has zero_csv 'zero.csv: is a character device'"

mkfifo "$tmp/fifo.urdf"
run fifo_model vehicle "$tmp/fifo.urdf"
check "FIFO model (fathom vehicle): exit 2" "[ $rc -eq 2 ] && has fifo_model 'fifo.urdf: is a FIFO (named pipe); a model file must be'"

mkfifo "$tmp/log.csv"
run fifo_log identify "$tmp/log.csv" --model "$model" --out "$tmp/o7"
check "FIFO identify log: exit 2" "[ $rc -eq 2 ] && has fifo_log 'log.csv: is a FIFO (named pipe); a log must be a regular file of at most 256 MiB' && [ ! -e $tmp/o7 ]"
run zero_log identify /dev/zero --model "$model" --out "$tmp/o8"
check "/dev/zero identify log: exit 2" "[ $rc -eq 2 ] && has zero_log '/dev/zero: is a character device; a log must be'"

# --- Empty paths and symbolic-link loops: exit 2 with a message, never "internal error".
ln -s "$tmp/loop" "$tmp/loop"
run empty_world run ""
check "run '': exit 2" "[ $rc -eq 2 ] && has empty_world 'the path is empty: expected a world file'"
run loop_world run "$tmp/loop"
check "run LOOP: exit 2" "[ $rc -eq 2 ] && has loop_world 'loop: cannot read the world file: Too many levels of symbolic links'"
run empty_vehicle vehicle ""
check "vehicle '': exit 2" "[ $rc -eq 2 ] && has empty_vehicle 'the MODEL path is empty'"
run loop_vehicle vehicle "$tmp/loop"
check "vehicle LOOP: exit 2" "[ $rc -eq 2 ] && has loop_vehicle 'cannot read the model file: Too many levels of symbolic links'"
run empty_identify identify "" --model "$model"
check "identify '': exit 2" "[ $rc -eq 2 ] && has empty_identify 'the LOG.csv path is empty'"
run empty_identify_model identify "$tmp/x.csv" --model ""
check "identify --model '': exit 2" "[ $rc -eq 2 ] && has empty_identify_model '--model: the path is empty'"
run loop_identify identify "$tmp/loop" --model "$model" --out "$tmp/o9"
check "identify LOOP: exit 2" "[ $rc -eq 2 ] && has loop_identify 'cannot read the log: Too many levels of symbolic links'"
run empty_out run "$SRC/worlds/default.world" --out ""
check "run --out '': exit 2" "[ $rc -eq 2 ] && has empty_out 'option --out: the path is empty'"
run loop_out run "$SRC/worlds/default.world" --out "$tmp/loop/run"
check "run --out through a loop: exit 2" "[ $rc -eq 2 ] && has loop_out 'cannot use it: Too many levels of symbolic links'"
# (./loop: a path, not a model name to look up on the model path)
rov '' "" | sed "s|model=\"$model\"|model=\"./loop\"|" >"$tmp/loopmodel.world"
run loop_model run "$tmp/loopmodel.world"
check "<vehicle model> LOOP: exit 2 with line" "[ $rc -eq 2 ] && has loop_model 'loopmodel.world:3: <vehicle model>: $tmp/loop: cannot read the model file: Too many levels of symbolic links'"
rov '<plugin file="./loop"/>' "" >"$tmp/loopplugin.world"
run loop_plugin run "$tmp/loopplugin.world"
check "<plugin file> LOOP: exit 2" "[ $rc -eq 2 ] && has loop_plugin 'plugin library $tmp/loop: cannot read the plugin library: Too many levels of symbolic links'"
for e in empty_world loop_world empty_vehicle loop_vehicle empty_identify loop_identify empty_out loop_out loop_model loop_plugin; do
  check "$e: no internal error" "! grep -q 'internal error' $tmp/$e.err"
done

# --- urdfdom drops a <collision> it cannot read: an error with file and line.
sed 's|<box size="0.457 0.575 0.254"/>|<capsule radius="0.1" length="0.4"/>|' "$model" >"$tmp/capsule.urdf"
if cmp -s "$model" "$tmp/capsule.urdf"; then echo "FAIL test setup: the BlueROV2 collision box was not found"; fail=1; fi
line=$(grep -n '<capsule' "$tmp/capsule.urdf" | head -1 | cut -d: -f1)
run capsule vehicle "$tmp/capsule.urdf"
check "dropped <collision>: exit 2 with file:line" \
  "[ $rc -eq 2 ] && grep -q \"capsule.urdf:[0-9]*: <collision> of link 'base_link' could not be read (urdfdom: Unknown geometry type 'capsule')\" $tmp/capsule.err"
coll_line=$(grep -o 'capsule.urdf:[0-9]*' "$tmp/capsule.err" | head -1 | cut -d: -f2)
check "dropped <collision>: the line is the <collision> element's" \
  "[ -n '$coll_line' ] && sed -n '${coll_line}p' $tmp/capsule.urdf | grep -q '<collision' && [ $coll_line -le $line ]"
check "dropped <collision>: urdfdom prints nothing of its own" "! grep -q '^Error:' $tmp/capsule.err"

# --- Two vehicles at the same pose.
cat >"$tmp/pair.world" <<EOF
<world name="pair">
  <physics step="0.001" duration="0.5"/>
  <vehicle name="a" model="$model"><pose xyz="0 0 5"/></vehicle>
  <vehicle name="b" model="$model"><pose xyz="0 0 5"/></vehicle>
</world>
EOF
run pair run "$tmp/pair.world" --out "$tmp/o10"
check "overlapping vehicles: exit 2, both named, no run dir" \
  "[ $rc -eq 2 ] && has pair \"pair.world:4: vehicles 'a' (line 3) and 'b' overlap at their start poses\" && has pair 'contacts=\"false\"' && [ ! -e $tmp/o10 ]"
sed 's|duration="0.5"|duration="0.5" contacts="false"|' "$tmp/pair.world" >"$tmp/pair_off.world"
run pair_off run "$tmp/pair_off.world" --out "$tmp/o11" --quiet
check "contacts off: runs, nobody pushed (final x = 0 to 1e-9)" \
  "[ $rc -eq 0 ] && tail -1 $tmp/o11/a.csv | awk -F, '{exit !(\$2 < 1e-9 && \$2 > -1e-9 && \$9 < 1e-9 && \$9 > -1e-9)}'"

# --- Small ones.
rov '<velocity uvw="1500 0 0"/>' "" >"$tmp/fast.world"
run fast run "$tmp/fast.world" --out "$tmp/o12"
check "initial velocity beyond the bound: exit 2 (not 3) with line, no run dir" \
  "[ $rc -eq 2 ] && has fast 'fast.world:4: <velocity uvw>: |u| = 1500 m/s is beyond the sanity bound 1000 m/s' && [ ! -e $tmp/o12 ]"
rov '<plugin file="static_allocation"/><plugin file="thrusters" rate="100"/>' "" >"$tmp/rate.world"
run rate run "$tmp/rate.world" --out "$tmp/o13"
check "thrusters with rate=: exit 2 at load (not 4), no run dir" \
  "[ $rc -eq 2 ] && has rate 'thrusters must run at the physics rate (remove rate= from its <plugin>)' && [ ! -e $tmp/o13 ]"
rov '' ' step="0x1p-10"' | sed 's|step="0.001" ||' >"$tmp/hex.world"
run hex run "$tmp/hex.world" --out "$tmp/o14"
check "hexadecimal step: exit 2" "[ $rc -eq 2 ] && has hex \"hex.world:2: <physics step>: expected a number, got '0x1p-10'\""
run hex_set run "$SRC/worlds/default.world" --set physics.duration=InFiNiTy --out "$tmp/o15"
check "--set duration=InFiNiTy: exit 2" "[ $rc -eq 2 ] && has hex_set \"expected a number, got 'InFiNiTy'\""
run hex_param run "$SRC/worlds/default.world" --set "vehicle[rov].plugin[scripted_wrench].constant[0].wrench=0x1p3 0 0 0 0 0" --out "$tmp/o16"
check "hexadecimal plugin parameter: exit 2" "[ $rc -eq 2 ] && has hex_param '0x1p3'"
run plugins_empty plugins ""
check "plugins '': exit 2, nothing listed" "[ $rc -eq 2 ] && has plugins_empty 'the NAME is empty' && ! grep -q scripted_wrench $tmp/plugins_empty.out"
printf '<?xml version="1.0"?>\n<!-- run it with\n     fathom run w.world --out x -->\n<world name="c"/>\n' >"$tmp/comment.world"
run comment run "$tmp/comment.world" --out "$tmp/o17"
check "'--' in a comment: exit 2 with line" "[ $rc -eq 2 ] && has comment \"comment.world:3: '--' inside an XML comment\""

# --- Long runs.
rov '' '' | sed 's|step="0.001" duration="0.1"|step="1e-9" duration="1e6"|' >"$tmp/long.world"
run long run "$tmp/long.world" --out "$tmp/o18"
check "1e15 steps: exit 2 with a timed estimate, no run dir" \
  "[ $rc -eq 2 ] && has long 'long.world:2: <physics>: 1e+15 physics steps (duration 1e+06 s / step 1e-09 s) is more than the 1e+09 a run may take without --allow-long: at ' && has long 'steps, timed) it would take about ' && has long 'years; pass --allow-long' && [ ! -e $tmp/o18 ]"
rov '' '' | sed 's|step="0.001" duration="0.1"|step="1e-9" duration="1e7"|' >"$tmp/longer.world"
run longer run "$tmp/longer.world" --out "$tmp/o20" --allow-long
check "1e16 steps (the issue's duration=1e7 step=1e-9): exit 2 even with --allow-long" \
  "[ $rc -eq 2 ] && has longer 'longer.world:2: <physics>: 1e+16 physics steps (duration 1e+07 s / step 1e-09 s) is more than any run can take (2^53' && has longer 'it would take about ' && [ ! -e $tmp/o20 ]"
timeout 3 "$FATHOM" run "$tmp/long.world" --out "$tmp/o19" --allow-long --quiet 2>"$tmp/allow.err"; rc=$?
check "--allow-long: it runs (stopped by timeout, the log opened)" "[ $rc -eq 124 ] && [ -e $tmp/o19/rov.csv ] && ! grep -q error $tmp/allow.err"

exit $fail
