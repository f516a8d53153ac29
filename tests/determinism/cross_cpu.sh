#!/usr/bin/env bash
# One machine standing in for others: a short run of each scenario given must give one
# trajectory_hash under every Embree ISA this CPU has, under glibc hwcaps masks (no FMA, no AVX2,
# no AVX: the libm code paths of older CPUs), with ASLR off and on, and from another working
# directory (docs/determinism.md). Usage: cross_cpu.sh HAPSIM SOURCE_DIR SIM_S SCENARIO...
set -euo pipefail
hapsim=$1 src=$2 sim_s=$3
shift 3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Embree ISAs: sse2 on every x86-64 CPU, the others when /proc/cpuinfo lists what Embree needs
flags=" $(grep -m1 '^flags' /proc/cpuinfo | cut -d: -f2) "
has() { for f in "$@"; do [[ $flags == *" $f "* ]] || return 1; done; }
isas=(sse2)
has sse4_2 && isas+=(sse4.2)
has avx && isas+=(avx)
has avx2 fma bmi1 bmi2 lzcnt && isas+=(avx2)
has avx512f avx512dq avx512cd avx512bw avx512vl && isas+=(avx512)

status=0
for scenario in "$@"; do
  hash_of() {  # hash_of NAME [env and wrapper words...]: runs, prints the trajectory_hash
    local name=$1
    shift
    local out="$work/$(basename "$scenario" .lua)-$name"
    (cd "${RUN_DIR:-$src}" && "$@" "$hapsim" run "$src/$scenario" --no-render --quiet \
      --set "limits.sim_time_s=$sim_s" --out "$out" >/dev/null 2>"$out.err" || true)
    sed -n 's/.*"trajectory_hash": *"\([0-9a-f]*\)".*/\1/p' "$out/result.json" 2>/dev/null ||
      cat "$out.err" >&2
  }
  declare -A hashes=()
  for isa in "${isas[@]}"; do hashes[isa=$isa]=$(hash_of "isa-$isa" env HAPSIM_EMBREE_ISA=$isa); done
  for mask in -FMA -AVX2 -AVX,-AVX2,-FMA,-FMA4; do
    hashes[hwcaps=$mask]=$(hash_of "hwcaps$mask" env GLIBC_TUNABLES=glibc.cpu.hwcaps=$mask)
  done
  hashes[aslr-off]=$(hash_of aslr-off setarch "$(uname -m)" -R)
  hashes[aslr-on]=$(hash_of aslr-on env)
  mkdir -p "$work/elsewhere"
  hashes[cwd-elsewhere]=$(RUN_DIR="$work/elsewhere" hash_of cwd env)
  want=${hashes[isa=sse2]}
  for variant in "${!hashes[@]}"; do
    got=${hashes[$variant]}
    if [[ -z $want || $got != "$want" ]]; then
      echo "FAIL $scenario $variant: trajectory_hash '$got', isa=sse2 gave '$want'"
      status=1
    else
      echo "ok   $scenario $variant: $got"
    fi
  done
  unset hashes
done
exit $status
