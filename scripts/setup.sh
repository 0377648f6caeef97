#!/usr/bin/env bash
# Installs what fathom needs from Debian's packages (only what is missing; sudo
# when not root), then configures and builds it (CMake, Release) into build/.
# Usage: scripts/setup.sh [extra cmake -D options]
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config git
  libbullet-dev          # Bullet, double precision (bullet-float64)
  liburdfdom-dev         # URDF parser
  libtinyxml2-dev        # world files, <gazebo> blocks
  libeigen3-dev
  libassimp-dev          # meshes
  nlohmann-json3-dev     # summary.json
  libgtest-dev libgmock-dev
  libbenchmark-dev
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
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j "$jobs" 2>&1 | grep -E "error|warning|Error" >&2 || true
# The build must have succeeded: grep above only filters the noise.
cmake --build build -j "$jobs" >/dev/null
echo "[setup] built build/bin/fathom" >&2
