#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the default scenario into runs/demo.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${HAPSIM_BUILD_DIR:-$root/build}
bash "$root/scripts/build.sh"
"$build/apps/hapsim" demo --out "$root/runs/demo" "$@"
