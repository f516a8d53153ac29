#!/usr/bin/env bash
# `cmake --install` into a fresh prefix under the build folder; then, against that prefix only:
# examples/planner_only configured, built and run (it plans to its goal), a consumer of all three
# exported targets built and run, and the installed hapsim's data found beside it.
# Usage: install.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
scratch=$build/test-tmp/install
rm -rf "$scratch"
mkdir -p "$scratch"
prefix=$scratch/prefix
cmake --install "$build" --prefix "$prefix" >"$scratch/install.log"

for f in bin/hapsim lib/libhapsim_core.a lib/libhapsim_planner.a include/hapsim/core/stats.h \
  include/hapsim/planner/hap.h \
  lib/cmake/hapsim/hapsimConfig.cmake lib/cmake/hapsim/hapsimConfigVersion.cmake \
  share/hapsim/assets/terrain/hills.ply share/hapsim/scenarios/demo.lua \
  share/hapsim/scenarios/lib/validation.lua share/hapsim/docs/cli.md; do
  [[ -e $prefix/$f ]] || { echo "FAIL: $f is not installed"; exit 1; }
done
if find "$prefix/share/hapsim/scenarios" -name '*.cpp' -o -name '*.h' | grep -q .; then
  echo "FAIL: sources installed as scenarios"; exit 1
fi

# only the prefix: no source-tree include path, no build folder on CMAKE_PREFIX_PATH
cmake -S "$src/examples/planner_only" -B "$scratch/example" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release >"$scratch/example.log"
cmake --build "$scratch/example" >>"$scratch/example.log"
"$scratch/example/plan"

cmake -S "$src/tests/install/consumer" -B "$scratch/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release >"$scratch/consumer.log"
cmake --build "$scratch/consumer" >>"$scratch/consumer.log"
"$scratch/consumer/consumer"

# an unknown component is refused by name
mkdir -p "$scratch/badcomp"
printf 'cmake_minimum_required(VERSION 3.25)\nproject(b NONE)\nfind_package(hapsim REQUIRED COMPONENTS physics)\n' \
  >"$scratch/badcomp/CMakeLists.txt"
if cmake -S "$scratch/badcomp" -B "$scratch/badcomp/build" -DCMAKE_PREFIX_PATH="$prefix" \
  >"$scratch/badcomp.log" 2>&1; then
  echo "FAIL: find_package(hapsim COMPONENTS physics) succeeded"; exit 1
fi
grep -q "unknown hapsim component 'physics'" "$scratch/badcomp.log" ||
  { echo "FAIL: no message naming the unknown component"; cat "$scratch/badcomp.log"; exit 1; }

# the installed tool finds its scenarios and terrains beside itself, from any folder
mkdir -p "$scratch/empty"
status=0
(cd "$scratch/empty" && env -u HAPSIM_ASSETS -u HAPSIM_SCENARIOS "$prefix/bin/hapsim" demo \
  --no-render --quiet --set limits.sim_time_s=2 --out run) || status=$?
[[ $status == 1 ]] || { echo "FAIL: a 2 s installed demo exited $status, expected 1 (timeout)"; exit 1; }
grep -q "\"terrain\": \"$prefix/share/hapsim/assets/terrain/hills.ply\"" \
  "$scratch/empty/run/result.json" ||
  { echo "FAIL: the installed demo did not read the installed terrain:"; grep '"terrain"' "$scratch/empty/run/result.json"; exit 1; }
# HAPSIM_SCENARIOS still wins over the installed scripts: the source tree's demo.lua, whose
# terrain path is relative to it
status=0
(cd "$scratch/empty" && HAPSIM_SCENARIOS=$src/scenarios "$prefix/bin/hapsim" demo --no-render \
  --quiet --set limits.sim_time_s=2 --out run-env) || status=$?
[[ $status == 1 ]] || { echo "FAIL: a 2 s demo with HAPSIM_SCENARIOS exited $status"; exit 1; }
grep -q "\"terrain\": \"$src/assets/terrain/hills.ply\"" "$scratch/empty/run-env/result.json" ||
  { echo "FAIL: HAPSIM_SCENARIOS did not override:"; grep '"terrain"' "$scratch/empty/run-env/result.json"; exit 1; }

echo "ok: installed into $prefix ($(du -sh "$prefix" | cut -f1)), example and consumer built and ran"
