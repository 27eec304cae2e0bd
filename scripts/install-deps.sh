#!/usr/bin/env bash
# Installs what wmsim needs to build, test and render: the Debian 12 packages, and the npm
# packages of the MCAP check (tools/mcap-check). Idempotent: packages already present are skipped,
# apt-get is not called at all when nothing is missing, and npm only when the lock file changed.
# The two quick-start scripts (demo.sh, test.sh), test-sanitize.sh and fuzz.sh call it; build.sh
# does not (it says what is missing).
# Usage: scripts/install-deps.sh [--check]   (--check: list what is missing, exit 1 if anything is)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(
  build-essential cmake pkg-config
  libbox2d-dev libeigen3-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libosmesa6-dev libfreetype-dev fonts-dejavu-core libpng-dev
  ffmpeg gnuplot-nox time
  libboost-math-dev
  zlib1g-dev libzstd-dev libssl-dev
  pybind11-dev python3-dev python3-numpy python3-jsonschema
  clang-14 libclang-rt-14-dev clang-format
  slurm-wlm munge
  libns3-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# The MCAP export's check reads files with the reference MCAP library: npm ci from its
# package-lock.json, skipped when node_modules already holds exactly that lock.
check="$root/tools/mcap-check"
npm_current() { cmp -s "$check/package-lock.json" "$check/node_modules/.wmsim-installed-lock" 2>/dev/null; }

if [ "${1:-}" = "--check" ]; then
  # Without npm the MCAP check test says so itself; the build does not need it.
  if command -v npm >/dev/null && ! npm_current; then missing+=("the npm packages of tools/mcap-check"); fi
  if [ ${#missing[@]} -gt 0 ]; then
    echo "missing: ${missing[*]}"
    exit 1
  fi
  exit 0
fi

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
else
  echo "install-deps: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
if ! npm_current; then
  if command -v npm >/dev/null; then
    (cd "$check" && npm ci --no-audit --no-fund --loglevel=error)
    cp "$check/package-lock.json" "$check/node_modules/.wmsim-installed-lock"
  else
    echo "install-deps: npm not found; the MCAP check test (export/McapCheck) needs node 18+ and npm" >&2
  fi
fi
