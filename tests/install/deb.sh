#!/usr/bin/env bash
# The Debian package: `cpack -G DEB` makes hapsim_<version>_<arch>.deb; dpkg-deb checks its
# fields, dependencies and contents; lintian finds no error; unpacked into a scratch root, its
# hapsim runs the demo from an empty folder on the packaged data and drives the golden run.
# Usage: deb.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
scratch=$build/test-tmp/deb
rm -rf "$scratch"
mkdir -p "$scratch"
fail() { echo "FAIL: $*"; exit 1; }

version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$build/CMakeCache.txt")
arch=$(dpkg --print-architecture)
(cd "$scratch" && cpack --config "$build/CPackConfig.cmake" -G DEB -B "$scratch/out" >cpack.log 2>&1) ||
  { tail -20 "$scratch/cpack.log"; fail "cpack -G DEB"; }
deb=$scratch/out/hapsim_${version}_${arch}.deb
[[ -f $deb ]] || fail "no $deb (cpack wrote: $(ls "$scratch/out"))"

field() { dpkg-deb --field "$deb" "$1"; }
[[ $(field Package) == hapsim && $(field Version) == "$version" && $(field Architecture) == "$arch" ]] ||
  fail "control fields: $(field Package) $(field Version) $(field Architecture)"
depends=$(field Depends)
# the shared libraries hapsim links (dpkg-shlibdeps) and what it loads or reads at run time
for pkg in libbullet libassimp liblua5.4 libgdal libembree libsleef libegl1 libpng libfreetype \
  libisal libstdc++6 libc6 libegl-mesa0 libgl1-mesa-dri fonts-dejavu-core; do
  grep -q "\b$pkg" <<<"$depends" || fail "Depends lacks $pkg: $depends"
done

dpkg-deb --contents "$deb" >"$scratch/contents"
for f in ./usr/bin/hapsim ./usr/share/hapsim/assets/terrain/hills.ply \
  ./usr/share/hapsim/scenarios/demo.lua ./usr/share/doc/hapsim/copyright \
  ./usr/share/doc/hapsim/changelog.gz ./usr/lib/cmake/hapsim/hapsimConfig.cmake \
  ./usr/include/hapsim/planner/hap.h; do
  grep -q " $f\$" "$scratch/contents" || fail "$f is not in the package"
done

# lintian: errors fail; warnings are listed in docs/install.md
lintian --fail-on error --tag-display-limit 0 "$deb" >"$scratch/lintian.log" 2>&1 ||
  { cat "$scratch/lintian.log"; fail "lintian reports errors"; }
echo "lintian: $(grep -c '^E:' "$scratch/lintian.log" || true) errors, $(grep -c '^W:' "$scratch/lintian.log" || true) warnings"

# unpacked, not installed: the demo finds the packaged scenario and terrain beside its binary
dpkg-deb -x "$deb" "$scratch/root"
mkdir "$scratch/empty"
(cd "$scratch/empty" && env -u HAPSIM_ASSETS -u HAPSIM_SCENARIOS "$scratch/root/usr/bin/hapsim" \
  demo --quiet >"$scratch/demo.log" 2>&1) || { cat "$scratch/demo.log"; fail "hapsim demo"; }
run=$scratch/empty/runs/demo
for f in result.json final.png report.html; do [[ -s $run/$f ]] || fail "demo wrote no $f"; done
grep -q "\"terrain\": \"$scratch/root/usr/share/hapsim/assets/terrain/hills.ply\"" \
  "$run/result.json" || fail "the demo did not read the packaged terrain"
# the same run as the golden one (tests/golden/runs.tsv): the packaged binary is the built one
want=$(awk -F'\t' '$1 == "demo" {print $4}' "$src/tests/golden/runs.tsv")
grep -q "\"trajectory_hash\": \"$want\"" "$run/result.json" ||
  fail "packaged demo's trajectory_hash is not the golden $want: $(grep trajectory_hash "$run/result.json")"
echo "ok: $(basename "$deb") ($(du -k "$deb" | cut -f1) KiB, $(dpkg-deb --field "$deb" Installed-Size) KiB installed); demo reached the golden run"
