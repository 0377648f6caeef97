#!/usr/bin/env bash
# Every worlds/thesis/*.world loads and runs 2 simulated seconds with exit 0.
# usage: thesis_worlds_test.sh FATHOM_BINARY [WORLDS_DIR]
set -u
FATHOM="$1"
DIR="${2:-$(cd "$(dirname "$0")/../.." && pwd)/worlds/thesis}"
OUT="$(mktemp -d)"
trap 'rm -rf "$OUT"' EXIT
n=0; fail=0
for wf in "$DIR"/*.world; do
  [ -e "$wf" ] || { echo "no worlds in $DIR"; exit 1; }
  n=$((n + 1))
  name=$(basename "$wf" .world)
  "$FATHOM" run "$wf" --duration 2 --quiet --out "$OUT/$name" > "$OUT/$name.log" 2>&1
  rc=$?
  if [ $rc -ne 0 ]; then
    echo "FAIL $name: exit $rc"; cat "$OUT/$name.log"; fail=$((fail + 1))
  elif [ ! -s "$OUT/$name/summary.json" ]; then
    echo "FAIL $name: no summary.json"; fail=$((fail + 1))
  fi
done
echo "$((n - fail)) of $n thesis worlds ran"
[ $n -ge 28 ] || { echo "expected at least 28 worlds, found $n"; exit 1; }
[ $fail -eq 0 ]
