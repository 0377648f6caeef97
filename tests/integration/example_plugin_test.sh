#!/usr/bin/env bash
# The SDK as a plugin author meets it: install fathom, build examples/depth_pd
# out of tree with find_package(fathom), load it from a world, check it works.
# Env: FATHOM_BUILD (build tree), SRC (source tree), CMAKE.
set -eu
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$CMAKE" --install "$FATHOM_BUILD" --prefix "$tmp/prefix" >/dev/null
cp -r "$SRC/examples/depth_pd" "$tmp/src"
"$CMAKE" -S "$tmp/src" -B "$tmp/build" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
"$CMAKE" --build "$tmp/build" >/dev/null
test -f "$tmp/build/fathom_depth_pd.so"
# The installed fathom finds its own plugins next to itself, and the example through FATHOM_PLUGIN_PATH.
FATHOM_PLUGIN_PATH="$tmp/build" "$tmp/prefix/bin/fathom" plugins depth_pd | grep -q 'depth_pd  (controller'
# The world names its model (model="bluerov2_heavy"): the installed fathom finds it in its own
# share/fathom/models, so the world runs from anywhere (here a copy outside both trees).
mkdir -p "$tmp/tree" && cp "$tmp/src/depth_pd.world" "$tmp/tree/"
FATHOM_PLUGIN_PATH="$tmp/build" "$tmp/prefix/bin/fathom" run "$tmp/tree/depth_pd.world" \
  --out "$tmp/run" --quiet 2>"$tmp/err" || { cat "$tmp/err"; exit 1; }
[ ! -s "$tmp/err" ] || { echo "unexpected output:"; cat "$tmp/err"; exit 1; }
# After 20 s in water (hydrodynamics, restoring) the PD has brought the vehicle from 1 m to the 3 m set-point.
z=$(tail -1 "$tmp/run/rov.csv" | cut -d, -f4)
awk -v z="$z" 'BEGIN { exit !(z > 2.99 && z < 3.01) }' || { echo "final depth $z, expected 3 +- 0.01"; exit 1; }
# The short form's log column (Setup: host.LogColumn) and metric (Finish: host.Metric).
head -1 "$tmp/run/rov.csv" | tr , '\n' | grep -qx err_z || { echo "no err_z column"; exit 1; }
err=$(tail -1 "$tmp/run/rov.csv" | tr , '\n' | sed -n "$(head -1 "$tmp/run/rov.csv" | tr , '\n' | grep -nx err_z | cut -d: -f1)p")
awk -v e="$err" -v z="$z" 'BEGIN { d = 3 - z - e; exit !(d < 1e-3 && d > -1e-3) }' ||
  { echo "err_z $err is not 3 - z ($z)"; exit 1; }
grep -q '"rms_err_z"' "$tmp/run/summary.json" || { echo "no rms_err_z metric"; cat "$tmp/run/summary.json"; exit 1; }
# A bad parameter of the example is a clean error with exit code 2.
set +e
FATHOM_PLUGIN_PATH="$tmp/build" "$tmp/prefix/bin/fathom" run "$tmp/tree/depth_pd.world" \
  --out "$tmp/run2" --quiet --set "vehicle.plugin[depth_pd].kp=-1" 2>"$tmp/err"
rc=$?
set -e
[ $rc -eq 2 ] || { echo "expected exit 2, got $rc"; cat "$tmp/err"; exit 1; }
grep -q "kp and kd must be >= 0" "$tmp/err" || { cat "$tmp/err"; exit 1; }
echo "example plugin: built out of tree, loaded, final depth $z"
