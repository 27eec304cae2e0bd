#!/usr/bin/env bash
# Sets everything up and runs the main job on the shipped thesis scenario:
#   1. a 60 s run of variant T (the thesis's best world model) on the good network, every file
#      recorded, with its error summary;
#   2. a replay video of that run;
#   3. a small sweep (variants P and T, the three networks, 2 seeds of 60 s) and its box plots.
# Usage: scripts/demo.sh [OUT_DIR]   (default out/demo)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
wmsim="${WMSIM_BUILD_DIR:-$root/build}/sim/wmsim"
out="${1:-$root/out/demo}"
mkdir -p "$out"

echo
"$wmsim" run --variant T --network good --duration 60 --record full --out "$out/run"
echo
"$wmsim" render "$out/run" --out "$out/run.mp4"
echo
"$wmsim" sweep --variants P,T --networks good,medium,bad --seeds 2 --duration 60 --out "$out/sweep"
"$wmsim" compare "$out/sweep" P T

cat <<MSG

Where to look:
  $out/run/           the run: scenario.yaml, provenance.yaml (the code that made it), truth, sensors,
                      messages, estimates, errors, summary.csv
  $out/run.mp4        its replay (H.264, plays in a browser)
  $out/sweep/summary.csv                    P and T on the three networks, pooled over seeds
  $out/sweep/figures/compare-P-T-all.png    their box plots, like the thesis's figures
The whole thesis experiment (10 variants x 3 networks x 20 seeds x 180 s) is
  $wmsim sweep --out out/thesis && $wmsim report out/thesis
MSG
