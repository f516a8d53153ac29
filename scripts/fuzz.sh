#!/usr/bin/env bash
# Builds (if needed) and runs one libFuzzer target for SECONDS: bash scripts/fuzz.sh TARGET SECONDS
# TARGET: scenario | mesh | raster. Seeds come from tests/fuzz/corpus/TARGET (read only); what
# the fuzzer finds grows ${HAPSIM_FUZZ_BUILD_DIR:-build-fuzz}/corpus/TARGET, and a crash leaves
# its input in .../artifacts/ and makes this script exit non-zero. docs/testing.md has more.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${HAPSIM_FUZZ_BUILD_DIR:-$root/build-fuzz}
if [ $# -ne 2 ]; then
  echo "usage: bash scripts/fuzz.sh scenario|mesh|raster SECONDS" >&2
  exit 2
fi
target=$1
seconds=$2
case "$target" in scenario | mesh | raster) ;; *)
  echo "fuzz.sh: target '$target'; expected scenario, mesh or raster" >&2
  exit 2
  ;;
esac
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -lt 1 ]; then
  echo "fuzz.sh: SECONDS '$seconds'; expected a whole number >= 1" >&2
  exit 2
fi

bash "$root/scripts/setup.sh"
if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DHAPSIM_FUZZ=ON \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo >"$build.configure.log" 2>&1 ||
    { cat "$build.configure.log" >&2; exit 1; }
fi
cmake --build "$build" -j "$(nproc)" --target "fuzz_$target"

corpus=$build/corpus/$target
artifacts=$build/artifacts
mkdir -p "$corpus" "$artifacts"
dict=()
if [ -f "$root/tests/fuzz/$target.dict" ]; then dict=(-dict="$root/tests/fuzz/$target.dict"); fi
# -timeout: an input slower than this is a hang; -rss_limit_mb: one that grows past this eats memory
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export ASAN_OPTIONS=detect_leaks=1
export LSAN_OPTIONS=suppressions=$root/tests/fuzz/lsan.supp:print_suppressions=0
# HAPSIM_FUZZ_SEED fixes libFuzzer's mutations (CI sets it, so a run retraces one known path;
# 0, the default, draws a new seed each time)
"$build/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=3072 \
  -seed="${HAPSIM_FUZZ_SEED:-0}" \
  -print_final_stats=1 -artifact_prefix="$artifacts/$target-" "${dict[@]}" \
  "$corpus" "$root/tests/fuzz/corpus/$target"
