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

# 1. python3 with matplotlib and numpy
if ! "$PY" -c 'import matplotlib, numpy' 2>/dev/null; then
  echo "reproduce_thesis: $PY lacks matplotlib/numpy; installing python3-matplotlib python3-numpy with apt-get" >&2
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null; then SUDO=sudo; else
      echo "reproduce_thesis: error: not root and no sudo; install python3-matplotlib python3-numpy yourself" >&2; exit 1
    fi
  fi
  if ! { $SUDO apt-get update && $SUDO apt-get install -y python3-matplotlib python3-numpy; }; then
    echo "reproduce_thesis: error: apt-get install python3-matplotlib python3-numpy failed" >&2; exit 1
  fi
  "$PY" -c 'import matplotlib, numpy' || { echo "reproduce_thesis: error: matplotlib/numpy still not importable by $PY" >&2; exit 1; }
fi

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

# 4. table and figures
"$PY" "$ROOT/scripts/thesis_report.py" "$RUNS" "$RESULTS" "$RUNS/euler"
echo "reproduce_thesis: $RESULTS/table.md"
exit $status
