#!/usr/bin/env bash
# Installs hapsim's build and run dependencies from Debian's archive, idempotently.
# Runs `apt-get update` once, and only when a package is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libbullet-dev libassimp-dev libeigen3-dev
  liblua5.4-dev lua5.4
  libegl-dev libgl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri libpng-dev zlib1g-dev libisal-dev
  libfreetype-dev fonts-dejavu-core ffmpeg gnuplot-nox
  libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libcli11-dev
  libembree-dev libsleef-dev
  libgdal-dev
  clang-format
  clang libclang-rt-dev
  lintian chromium python3
  slurm-wlm munge parallel
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup: installing ${missing[*]}" >&2
sudo_cmd=""
if [ "$(id -u)" -ne 0 ]; then sudo_cmd="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo_cmd apt-get update -qq
$sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
