#!/usr/bin/env bash
# Runs one golden entry of tests/golden/runs.tsv and compares its outcome, sim time and
# trajectory_hash with the file's. Usage: check.sh HAPSIM SOURCE_DIR ID
# A difference fails; when it is intended, the commit that causes it updates runs.tsv with the
# line printed here and says why in its message (docs/determinism.md).
set -euo pipefail
hapsim=$1 src=$2 id=$3
line=$(awk -F'\t' -v id="$id" '$1 == id' "$src/tests/golden/runs.tsv")
[[ -n $line ]] || { echo "check.sh: no entry '$id' in tests/golden/runs.tsv" >&2; exit 2; }
IFS=$'\t' read -r _ want_outcome want_time want_hash args <<<"$line"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# the entry's arguments are hapsim's, relative to the source folder
read -r -a argv <<<"$args"
(cd "$src" && "$hapsim" "${argv[@]}" --out "$out/run" >"$out/log" 2>&1) || true
result=$(find "$out/run" -name result.json | head -1)
[[ -n $result ]] || { echo "FAIL $id: no result.json"; tail -5 "$out/log"; exit 1; }
# a top-level field of the (two-space indented) result.json, without quotes
field() { sed -n "s/^  \"$1\": *\"\{0,1\}\([^\",]*\)\"\{0,1\},\{0,1\}$/\1/p" "$result"; }
outcome=$(field outcome)
time=$(printf '%.2f' "$(field sim_time_s)")
hash=$(field trajectory_hash)
if [[ $outcome == "$want_outcome" && $time == "$want_time" && $hash == "$want_hash" ]]; then
  echo "ok   $id: $outcome at $time s, $hash"
else
  echo "FAIL $id: got $outcome at $time s, $hash; golden: $want_outcome at $want_time s, $want_hash"
  printf 'the line for runs.tsv if the change is intended:\n%s\t%s\t%s\t%s\t%s\n' \
    "$id" "$outcome" "$time" "$hash" "$args"
  exit 1
fi
