#!/usr/bin/env bash
# Builds wmsim in Release into build/ (or $WMSIM_BUILD_DIR). It installs nothing: the
# dependencies come from scripts/install-deps.sh, which the quick-start scripts (demo.sh, test.sh)
# run; a missing one is named here before the build starts.
# Usage: scripts/build.sh [extra cmake -D options]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if ! what=$(bash "$root/scripts/install-deps.sh" --check); then
  echo "build: $what; install them with: bash scripts/install-deps.sh (as root)" >&2
  exit 1
fi
build="${WMSIM_BUILD_DIR:-$root/build}"
# Warnings are errors in every build of the scripts (and so in CI): Debian 12 pins the compiler.
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DWMSIM_WERROR=ON "$@" >/dev/null
cmake --build "$build" -j"$(nproc)"
