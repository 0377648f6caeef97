#!/usr/bin/env bash
# The robustness study (results/robustness/README.md): improved SMC vs PID on
# the thesis lawnmower (E6) at 1.0 and 0.3 m/s, each under the same 50
# Latin-hypercube draws of a uniform +-25 % controller-model error
# (worlds/robustness/*.sweep). One command:
#   scripts/robustness_study.sh
# Environment: FATHOM=path/to/fathom (default: build/bin/fathom), JOBS=N
# (default: nproc), RUNS=dir for the plan folders (default: runs/robustness),
# RESULTS=dir (default: results/robustness).
# Writes RESULTS/max_abs_cte.md and .png (the distribution of max |cross-track
# error| after the approach per controller and speed) and RESULTS/rms_cte.md and .png.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FATHOM="${FATHOM:-$ROOT/build/bin/fathom}"
JOBS="${JOBS:-$(nproc)}"
RUNS="${RUNS:-$ROOT/runs/robustness}"
RESULTS="${RESULTS:-$ROOT/results/robustness}"
if [ ! -x "$FATHOM" ]; then
  echo "robustness_study: error: no fathom binary at $FATHOM: run scripts/setup.sh first, or set FATHOM=" >&2
  exit 1
fi
mkdir -p "$RUNS" "$RESULTS"
dirs=()
for s in smc_u1p0 pid_u1p0 smc_u0p3 pid_u0p3; do
  "$FATHOM" sweep plan "$ROOT/worlds/robustness/$s.sweep" --out "$RUNS/$s"
  # exit 5: some runs failed; they are recorded and listed by collect
  "$FATHOM" sweep run "$RUNS/$s" -j "$JOBS" || [ $? -eq 5 ]
  "$FATHOM" sweep collect "$RUNS/$s"
  dirs+=("$RUNS/$s")
done
"$FATHOM" sweep compare "${dirs[@]}" --metric max_abs_cte --out "$RESULTS/max_abs_cte" \
  --title "E6 lawnmower, 50 draws of +-25 % controller-model error: max |cross-track error| after the approach (m)"
"$FATHOM" sweep compare "${dirs[@]}" --metric rms_cte --out "$RESULTS/rms_cte" \
  --title "E6 lawnmower, 50 draws of +-25 % controller-model error: RMS cross-track error after the approach (m)"
