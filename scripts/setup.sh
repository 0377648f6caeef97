#!/usr/bin/env bash
# Installs what fathom needs from Debian's packages (only what is missing; sudo
# when not root), then configures and builds it (CMake, Release) into build/.
# Usage: scripts/setup.sh [extra cmake -D options]
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config git
  python3                # test scripts (standard library only)
  libbullet-dev          # Bullet, double precision (bullet-float64)
  liburdfdom-dev         # URDF parser
  libtinyxml2-dev        # world files, <gazebo> blocks
  libeigen3-dev
  libassimp-dev          # meshes
  nlohmann-json3-dev     # summary.json
  libgtest-dev libgmock-dev
  libbenchmark-dev
  libosmesa6-dev libgl-dev libpng-dev   # headless rendering (software OpenGL)
  libstb-dev fonts-dejavu-core          # overlay text, plots
  libceres-dev                          # fathom identify (system identification)
  libgsl-dev                            # sweep and sysid (normal, t, chi-square quantiles); tests: a reference ODE integrator (rk8pd)
  pybind11-dev python3-dev python3-numpy python3-pytest   # the Python module `fathom` (docs/python.md)
  python3-pandas                        # fathom.read_log(..) as a DataFrame (tested)
  ffmpeg                                # fathom render's mp4 (and ffprobe for its test)
  strace                                # tests: the installed fathom opens nothing in the source or build tree
  slurm-wlm munge        # fathom sweep slurm: the test starts its own single-node Slurm (docs/sweeps.md)
  python3-distributed    # fathom.sweep.run(plan, client=...) with a Dask client (docs/sweeps.md)
  clang libclang-rt-14-dev              # scripts/fuzz.sh: libFuzzer, ASan, UBSan (.ci/run)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "[setup] installing: ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

jobs=$(nproc 2>/dev/null || echo 2)
mkdir -p build
if ! cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >build/setup-configure.log 2>&1; then
  cat build/setup-configure.log >&2
  exit 1
fi
echo "[setup] building (log: build/setup-build.log)" >&2
if ! cmake --build build -j "$jobs" >build/setup-build.log 2>&1; then
  grep -E -A3 "error|Error" build/setup-build.log | head -60 >&2
  echo "[setup] build failed: see build/setup-build.log" >&2
  exit 1
fi
echo "[setup] built build/bin/fathom" >&2
