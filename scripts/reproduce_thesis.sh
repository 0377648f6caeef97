#!/usr/bin/env bash
# Reruns the thesis's chapter-5 experiments (worlds/thesis/*.world) and builds
# results/thesis/table.md plus the figures. One command:
#   scripts/reproduce_thesis.sh            (from anywhere)
# Environment: FATHOM=path/to/fathom (default: build/bin/fathom),
#              JOBS=N (default: nproc), RUNS=dir (default: runs/thesis),
#              RESULTS=dir (default: results/thesis).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PY=/usr/bin/python3
RUNS="${RUNS:-$ROOT/runs/thesis}"
RESULTS="${RESULTS:-$ROOT/results/thesis}"
JOBS="${JOBS:-$(nproc)}"

# 1. python3 with numpy (scripts/setup.sh installs python3-numpy). The figures
#    come from `fathom plot`; matplotlib is used for the report's extra
#    comparison figures only when it is installed.
if ! "$PY" -c 'import numpy' 2>/dev/null; then
  echo "reproduce_thesis: error: $PY cannot import numpy: run scripts/setup.sh (or apt-get install python3-numpy)" >&2
  exit 1
fi
"$PY" -c 'import matplotlib' 2>/dev/null ||
  echo "reproduce_thesis: python3-matplotlib is not installed: the figures are fathom plot's (results/thesis/plots/)" >&2

# 2. the fathom binary
if [ -z "${FATHOM:-}" ]; then
  for c in "$ROOT/build/bin/fathom"; do
    if [ -x "$c" ]; then FATHOM="$c"; break; fi
  done
fi
if [ -z "${FATHOM:-}" ] || [ ! -x "$FATHOM" ]; then
  echo "reproduce_thesis: error: no fathom binary: run scripts/setup.sh first, or set FATHOM=" >&2
  exit 1
fi
export FATHOM RUNS

# 3. every world, in parallel; again with integrator="euler" (fathom's
#    integrator before RK4), so the table says what the integrator changed
mkdir -p "$RUNS" "$RUNS/euler" "$RESULTS"
start=$(date +%s.%N)
status=0
ls "$ROOT"/worlds/thesis/*.world | xargs -P "$JOBS" -I{} sh -c '
  n=$(basename "$1" .world)
  if "$FATHOM" run "$1" --out "$RUNS/$n" --force --quiet > "$RUNS/$n.log" 2>&1; then
    echo "ok      $n"
  else
    echo "FAILED  $n (exit $?, see $RUNS/$n.log)"; exit 1
  fi
  if "$FATHOM" run "$1" --out "$RUNS/euler/$n" --force --quiet --set physics.integrator=euler \
       > "$RUNS/euler/$n.log" 2>&1; then
    echo "ok      $n (euler)"
  else
    echo "FAILED  $n (euler; exit $?, see $RUNS/euler/$n.log)"; exit 1
  fi' _ {} || status=1
end=$(date +%s.%N)
echo "reproduce_thesis: simulations took $(awk "BEGIN{printf \"%.1f\", $end - $start}") s wall with $JOBS jobs"

# 4. figures: fathom plot, each experiment's runs overlaid (e7_star_u0p3_smc
#    and e7_star_u0p3_pid -> plots/e7_star_u0p3/)
for g in $(ls "$RUNS" | grep -v "\.log$" | sed -nE 's/^(e[0-9]+_.*)_(pid|smc|simple|improved|qp|static)(_[a-z0-9]+)?$/\1/p; /^e10_/p' | sort -u); do
  runs=$(ls -d "$RUNS"/* | grep -E "/${g}(_(pid|smc|simple|improved|qp|static)(_[a-z0-9]+)?)?$" || true)
  dirs=""
  for r in $runs; do [ -f "$r/summary.json" ] && dirs="$dirs $r"; done
  [ -n "$dirs" ] || continue
  # shellcheck disable=SC2086
  "$FATHOM" plot $dirs --out "$RESULTS/plots/$g" --quiet || { echo "FAILED  fathom plot $g" >&2; status=1; }
done
echo "reproduce_thesis: figures in $RESULTS/plots/"

# 5. table (and matplotlib's comparison figures when it is installed)
"$PY" "$ROOT/scripts/thesis_report.py" "$RUNS" "$RESULTS" "$RUNS/euler"
echo "reproduce_thesis: $RESULTS/table.md"
exit $status
