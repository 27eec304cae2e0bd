#!/usr/bin/env bash
# Sets everything up and runs the whole test suite (ctest lists every case).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
ctest --test-dir "${WMSIM_BUILD_DIR:-$root/build}" --output-on-failure -j"$(nproc)"
