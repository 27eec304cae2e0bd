#!/usr/bin/env bash
# Installs the dependencies (if missing) and builds wmsim in Release into build/.
# Usage: scripts/build.sh [extra cmake -D options]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"
build="${WMSIM_BUILD_DIR:-$root/build}"
# Warnings are errors in every build of the scripts (and so in CI): Debian 12 pins the compiler.
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DWMSIM_WERROR=ON "$@" >/dev/null
cmake --build "$build" -j"$(nproc)"
