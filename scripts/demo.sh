#!/usr/bin/env bash
# Sets everything up and runs the main job: a 60 s run of the shipped thesis scenario.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh"
out="${1:-$root/out/demo}"
"${WMSIM_BUILD_DIR:-$root/build}/sim/wmsim" run --duration 60 --out "$out"
