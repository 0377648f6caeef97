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
# The world's model path is relative to the world file: run the copy inside the source tree's layout.
mkdir -p "$tmp/tree/examples" && cp -r "$SRC/models" "$tmp/tree/" && cp -r "$tmp/src" "$tmp/tree/examples/depth_pd"
FATHOM_PLUGIN_PATH="$tmp/build" "$tmp/prefix/bin/fathom" run "$tmp/tree/examples/depth_pd/depth_pd.world" \
  --out "$tmp/run" --quiet
# After 20 s the PD has brought the vehicle from 1 m to the 3 m set-point.
z=$(tail -1 "$tmp/run/rov.csv" | cut -d, -f4)
awk -v z="$z" 'BEGIN { exit !(z > 2.99 && z < 3.01) }' || { echo "final depth $z, expected 3 +- 0.01"; exit 1; }
# A bad parameter of the example is a clean error with exit code 2.
set +e
FATHOM_PLUGIN_PATH="$tmp/build" "$tmp/prefix/bin/fathom" run "$tmp/tree/examples/depth_pd/depth_pd.world" \
  --out "$tmp/run2" --quiet --set "vehicle.plugin.kp=-1" 2>"$tmp/err"
rc=$?
set -e
[ $rc -eq 2 ] || { echo "expected exit 2, got $rc"; cat "$tmp/err"; exit 1; }
grep -q "kp and kd must be >= 0" "$tmp/err" || { cat "$tmp/err"; exit 1; }
echo "example plugin: built out of tree, loaded, final depth $z"
