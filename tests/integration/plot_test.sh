#!/usr/bin/env bash
# `fathom plot` end to end: the default figures of a path-following run and of
# a run without a path, two runs overlaid, --columns, and bad input (exit 2
# with a message naming the problem). Env: FATHOM (the binary), SRC (source tree).
set -u
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
png_size() { /usr/bin/python3 -c "import struct,sys; d=open(sys.argv[1],'rb').read(24); assert d[:8]==b'\x89PNG\r\n\x1a\n'; print(*struct.unpack('>II', d[16:24]))" "$1"; }

"$FATHOM" run "$SRC/worlds/thesis/e7_star_u0p3_smc.world" --duration 40 --out "$tmp/smc" --quiet || fail "run smc"
"$FATHOM" run "$SRC/worlds/thesis/e7_star_u0p3_pid.world" --duration 40 --out "$tmp/pid" --quiet || fail "run pid"
"$FATHOM" run "$SRC/worlds/default.world" --duration 5 --out "$tmp/default" --quiet || fail "run default"
head -1 "$tmp/smc/rov.csv" | tr , '\n' | grep -qx path_ref_x || fail "guidance logs no path_ref_x"

# One path-following run: every figure, in RUN_DIR/plots, each named on stderr.
"$FATHOM" plot "$tmp/smc" 2>"$tmp/err" || { cat "$tmp/err"; fail "plot smc"; }
for f in top states tau thrusters cte; do
  test -s "$tmp/smc/plots/rov_$f.png" || fail "no rov_$f.png"
  grep -q "plot -> $tmp/smc/plots/rov_$f.png" "$tmp/err" || fail "rov_$f.png not reported"
done
[ "$(png_size "$tmp/smc/plots/rov_top.png")" = "1200 796" ] || fail "top view size $(png_size "$tmp/smc/plots/rov_top.png")"
# states: the variables with references (z roll pitch yaw u v r here: pid on z roll pitch, smc on u v yaw, guidance r): 7 panels
[ "$(png_size "$tmp/smc/plots/rov_states.png")" = "1200 $((36 + 7 * 260))" ] || fail "states size $(png_size "$tmp/smc/plots/rov_states.png")"
# No path, no thrusters in the default world: top, states, tau only.
"$FATHOM" plot "$tmp/default" --out "$tmp/dplots" --quiet 2>"$tmp/err" || { cat "$tmp/err"; fail "plot default"; }
[ ! -s "$tmp/err" ] || fail "--quiet printed: $(cat "$tmp/err")"
[ "$(ls "$tmp/dplots" | tr '\n' ' ')" = "rov_states.png rov_tau.png rov_top.png " ] || fail "default figures: $(ls "$tmp/dplots")"
# Two runs overlaid (one thruster figure each); --out is required then.
"$FATHOM" plot "$tmp/smc" "$tmp/pid" --out "$tmp/cmp" --quiet || fail "plot two runs"
for f in top states tau smc_thrusters pid_thrusters cte; do test -s "$tmp/cmp/rov_$f.png" || fail "no cmp rov_$f.png"; done
"$FATHOM" plot "$tmp/smc" "$tmp/pid" 2>"$tmp/err"; [ $? -eq 2 ] || fail "two runs without --out"
grep -q "say where the figures go with --out DIR" "$tmp/err" || fail "message: $(cat "$tmp/err")"
# --columns: one panel per column.
"$FATHOM" plot "$tmp/smc" --columns cte,thrust_1,qp_iters --out "$tmp/cols" --quiet || fail "--columns"
[ "$(png_size "$tmp/cols/rov_columns.png")" = "1200 $((36 + 3 * 260))" ] || fail "columns size"
"$FATHOM" plot "$tmp/smc" --columns cte,thrust_l --out "$tmp/cols2" 2>"$tmp/err"; [ $? -eq 2 ] || fail "bad column exit"
grep -q "no run has a column 'thrust_l' (did you mean 'thrust_1'?)" "$tmp/err" || fail "message: $(cat "$tmp/err")"
# Bad input.
"$FATHOM" plot "$tmp/nothere" 2>"$tmp/err"; [ $? -eq 2 ] || fail "missing dir exit"
grep -q "is not a directory" "$tmp/err" || fail "message: $(cat "$tmp/err")"
"$FATHOM" plot "$tmp/smc" --vehicle rvo 2>"$tmp/err"; [ $? -eq 2 ] || fail "bad vehicle exit"
grep -q "no vehicle 'rvo'.*did you mean 'rov'" "$tmp/err" || fail "message: $(cat "$tmp/err")"
# A log cut in its last row (an interrupted run) still plots; a short row inside is an error with its line.
mkdir -p "$tmp/cut" && head -c 20000 "$tmp/default/rov.csv" >"$tmp/cut/rov.csv"
"$FATHOM" plot "$tmp/cut" --quiet || fail "truncated last row"
mkdir -p "$tmp/bad" && { head -3 "$tmp/default/rov.csv"; echo "1,2,3"; tail -2 "$tmp/default/rov.csv"; } >"$tmp/bad/rov.csv"
"$FATHOM" plot "$tmp/bad" 2>"$tmp/err"; [ $? -eq 2 ] || fail "short row exit"
grep -q "$tmp/bad/rov.csv:4: expected 20 fields, got 3" "$tmp/err" || fail "message: $(cat "$tmp/err")"
echo "fathom plot: ok"
