#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang with ASan + UBSan, in build-fuzz/)
# and runs each for a bounded time on a seed corpus made from the repository's
# own worlds, models and plugin elements (nothing is committed but fuzz/seeds,
# the minimized cases of earlier findings). Fails on any crash, hang (a single
# input over 10 s), out-of-memory (2 GiB), leak or sanitizer report; the input
# that did it is kept in build-fuzz/artifacts/ (rerun it: build-fuzz/bin/<target> <file>).
#
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET (default 60)] [TARGET ...]
# Prints one line per target with its executions; build-fuzz/fuzz-summary.txt keeps them.
set -euo pipefail
cd "$(dirname "$0")/.."
src=$(pwd)
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_world fuzz_urdf fuzz_identify_csv fuzz_plugin_params fuzz_sweep)
build=${FATHOM_FUZZ_BUILD:-build-fuzz}
jobs=$(nproc 2>/dev/null || echo 2)

echo "[fuzz] building ${targets[*]} in $build/ (clang, ASan + UBSan + libFuzzer)" >&2
mkdir -p "$build"
if ! CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFATHOM_FUZZ=ON \
     -DFATHOM_BUILD_TESTS=OFF -DFATHOM_BUILD_BENCH=OFF >"$build/fuzz-configure.log" 2>&1; then
  cat "$build/fuzz-configure.log" >&2
  exit 1
fi
if ! cmake --build "$build" -j "$jobs" --target "${targets[@]}" >"$build/fuzz-build.log" 2>&1; then
  grep -E -A3 "error" "$build/fuzz-build.log" | head -60 >&2
  echo "[fuzz] build failed: see $build/fuzz-build.log" >&2
  exit 1
fi

# --- Seed corpora, from the repository's files.
seeds="$build/seeds"
rm -rf "$seeds"
mkdir -p "$seeds"/{fuzz_world,fuzz_urdf,fuzz_identify_csv,fuzz_plugin_params,fuzz_sweep}
find worlds tests/data -name '*.world' -exec cp --backup=numbered -t "$seeds/fuzz_world" {} +
find models tests/data -name '*.urdf' -exec cp --backup=numbered -t "$seeds/fuzz_urdf" {} +
find worlds tests/data docs -name '*.sweep' -exec cp --backup=numbered -t "$seeds/fuzz_sweep" {} +
/usr/bin/python3 - "$seeds" <<'EOF'
import glob, math, os, re, sys
seeds = sys.argv[1]
# Every <plugin> element of the shipped worlds, alone: the parameter fuzzer's seeds.
n = 0
for f in sorted(glob.glob("worlds/**/*.world", recursive=True)):
    text = open(f).read()
    for m in re.finditer(r"<plugin\b[^>]*?/>|<plugin\b[^>]*[^/]>.*?</plugin>", text, re.S):
        n += 1
        open(os.path.join(seeds, "fuzz_plugin_params", "p%03d.xml" % n), "w").write(m.group(0))
# Logs as fathom writes them (the columns identify reads), a few rows each.
def log(name, cols, rows):
    with open(os.path.join(seeds, "fuzz_identify_csv", name), "w") as out:
        out.write(",".join(cols) + "\n")
        for r in rows:
            out.write(",".join(r) + "\n")
state = ["t", "x", "y", "z", "roll", "pitch", "yaw", "u", "v", "w", "p", "q", "r"]
tau = ["tau_X", "tau_Y", "tau_Z", "tau_K", "tau_M", "tau_N"]
def row(k, extra):
    t = 0.02 * k
    s = [t, 0, 0, 2, 0, 0, 0.1 * t, 0.3 * math.sin(t), 0.1 * math.cos(t), 0, 0, 0, 0.05 * math.sin(2 * t)]
    return [repr(v) for v in s + extra(t)]
log("tau.csv", state + tau, [row(k, lambda t: [20 * math.sin(t), 5, 0, 0, 0, 0.5]) for k in range(40)])
log("thrust.csv", state + ["thrust_%d" % i for i in range(1, 9)],
    [row(k, lambda t: [10 * math.sin(t + i) for i in range(8)]) for k in range(40)])
log("rpm.csv", state + ["rpm_%d" % i for i in range(1, 9)],
    [row(k, lambda t: [1500 * math.sin(t + i) for i in range(8)]) for k in range(40)])
rows = [row(k, lambda t: [1, 2, 0, 0, 0, 3]) for k in range(20)]
rows[5][8] = "nan"
rows[9] = rows[9][:4]
log("gaps.csv", state + tau, rows)
EOF
# Minimized cases of earlier findings, committed.
for t in "${targets[@]}"; do
  [ -d "fuzz/seeds/$t" ] && cp fuzz/seeds/"$t"/* "$seeds/$t/" 2>/dev/null || true
done

# --- Run.
mkdir -p "$build/artifacts" "$build/corpus"
summary="$build/fuzz-summary.txt"
: >"$summary"
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# The same third-party suppressions as the sanitizer build of the test suite.
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$src/.ci/lsan.supp:print_suppressions=0}
failed=0
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  mkdir -p "$corpus"
  logf="$build/$t.log"
  echo "[fuzz] $t: ${seconds} s ..." >&2
  set +e
  (cd "$build" && "bin/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="artifacts/$t-" "corpus/$t" "seeds/$t") >"$logf" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$logf" | grep -o '[0-9]*$' | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$logf" | tail -1 | grep -o '[0-9]*')
  line=$(printf '%-20s %10s executions in %s s, coverage %s edges, exit %d' "$t" "${execs:-?}" "$seconds" "${cov:-?}" "$rc")
  echo "$line" | tee -a "$summary" >&2
  if [ "$rc" -ne 0 ]; then
    failed=1
    echo "[fuzz] $t FAILED: see $logf; the input is in $build/artifacts/:" >&2
    grep -E "ERROR|SUMMARY|fuzz: unexpected|Test unit written" "$logf" | head -20 >&2
  fi
done
[ "$failed" -eq 0 ] && echo "[fuzz] no crash, hang, leak or sanitizer report" >&2
exit "$failed"
