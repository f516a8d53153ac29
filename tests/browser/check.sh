#!/usr/bin/env bash
# Every kind of HTML page hapsim writes, made small, opened in headless Chromium by
# scripts/browser_check.py: a sweep's rendered run reports, the comparison report of two runs and
# a validation report. Screenshots go to BUILD_DIR/test-tmp/browser/shots for a person to look at.
# Usage: check.sh HAPSIM SOURCE_DIR BUILD_DIR
set -euo pipefail
hapsim=$1 src=$2 build=$3
work=$build/test-tmp/browser
rm -rf "$work"
mkdir -p "$work"
here=$src/tests/browser

"$hapsim" sweep "$here/tiny_sweep.lua" --render --jobs 2 --out "$work/pages/sweep" \
  >"$work/sweep.log" 2>&1 || [[ $? == 1 ]] || { cat "$work/sweep.log"; exit 1; }
"$hapsim" report "$work/pages/sweep/runs/demo-s1" "$work/pages/sweep/runs/demo-s2" \
  --out "$work/pages/compare" >"$work/report.log" 2>&1 || { cat "$work/report.log"; exit 1; }
"$hapsim" validate "$here/tiny_validate.lua" --jobs 2 --out "$work/pages/validate" \
  >"$work/validate.log" 2>&1 || [[ $? == 1 ]] || { cat "$work/validate.log"; exit 1; }

pages=$(find "$work/pages" -name '*.html' | wc -l)
[[ $pages -ge 4 ]] || { echo "FAIL: only $pages HTML pages written"; find "$work/pages" -name '*.html'; exit 1; }
python3 "$src/scripts/browser_check.py" --shots "$work/shots" "$work/pages"
