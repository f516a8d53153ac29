#!/usr/bin/env bash
# Installs missing dependencies, then configures and builds hapsim into ${HAPSIM_BUILD_DIR:-build}.
# Extra arguments go to CMake's configure step (e.g. -DHAPSIM_SANITIZE=ON).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${HAPSIM_BUILD_DIR:-$root/build}
bash "$root/scripts/setup.sh"
werror=OFF
if [ "${CI:-}" = "true" ]; then werror=ON; fi
cmake -S "$root" -B "$build" -DHAPSIM_WERROR=$werror "$@" >"$build.configure.log" 2>&1 ||
  { cat "$build.configure.log" >&2; exit 1; }
cmake --build "$build" -j "$(nproc)"
