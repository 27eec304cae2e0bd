#!/usr/bin/env bash
# Installs the dependencies (if missing) and builds wmsim in Release into build/.
# Usage: scripts/build.sh [extra cmake -D options]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"
# The MCAP export's check reads files with the reference MCAP library (tools/mcap-check): npm ci
# from its package-lock.json, skipped when node_modules already holds exactly that lock.
check="$root/tools/mcap-check"
if ! cmp -s "$check/package-lock.json" "$check/node_modules/.wmsim-installed-lock" 2>/dev/null; then
  if command -v npm >/dev/null; then
    (cd "$check" && npm ci --no-audit --no-fund --loglevel=error)
    cp "$check/package-lock.json" "$check/node_modules/.wmsim-installed-lock"
  else
    echo "build: npm not found; the MCAP check test (export/McapCheck) needs node 18+ and npm" >&2
  fi
fi
build="${WMSIM_BUILD_DIR:-$root/build}"
# Warnings are errors in every build of the scripts (and so in CI): Debian 12 pins the compiler.
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DWMSIM_WERROR=ON "$@" >/dev/null
cmake --build "$build" -j"$(nproc)"
