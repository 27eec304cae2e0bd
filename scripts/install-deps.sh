#!/usr/bin/env bash
# Installs the Debian 12 packages wmsim needs to build, test and render.
# Idempotent: packages already present are skipped, and apt-get is not called at all
# when nothing is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libbox2d-dev libeigen3-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libosmesa6-dev libfreetype-dev fonts-dejavu-core libpng-dev
  ffmpeg gnuplot-nox time
  libboost-math-dev
  zlib1g-dev libzstd-dev libssl-dev
  pybind11-dev python3-dev python3-numpy
  clang-14 libclang-rt-14-dev clang-format
  slurm-wlm munge
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
