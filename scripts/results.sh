#!/usr/bin/env bash
# The thesis experiment (all ten variants, three networks, 20 seeds, 180 s) and its report, copied
# into docs/results.md with its figures under docs/results/, so a reader sees the results without
# running anything; then "Beyond the thesis" (scripts/beyond-study.sh) after it. The robustness of
# the verdicts to the parameters the thesis does not state is docs/robustness.md
# (scripts/robustness-study.sh, apart: it takes hours).
# Usage: scripts/results.sh [OUT_DIR]   (default out/thesis; an interrupted sweep resumes there)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out/thesis}"
bash "$root/scripts/build.sh"
wmsim="${WMSIM_BUILD_DIR:-$root/build}/sim/wmsim"
start=$(date +%s)
swept="$("$wmsim" sweep --seeds 20 --record samples --out "$out")"  # every run keeps its samples: exact pooled quantiles
took=$(( $(date +%s) - start ))
echo "$swept"
# The page quotes the wall time of the sweep that made every run; a resumed sweep keeps it.
source "$root/scripts/study-doc.sh"
kept="$(kept_wall_seconds "$out" "$took" "$swept")"
took="${kept:-$took}"
beyond="$(dirname "$out")/beyond"
bash "$root/scripts/beyond-study.sh" 20 180 "$beyond"
"$wmsim" report "$out"
mkdir -p "$root/docs/results"
cp "$out"/figures/*.png "$root/docs/results/"
per_run_csv "$out" > "$root/docs/results/per-run.csv"
{
  echo "# Results: the thesis experiment reproduced"
  echo
  echo "The full default sweep (10 variants x 3 networks x 20 seeds x 180 s of the thesis scenario at record level samples, $(nproc) worker"
  echo "processes, ${took} s of wall time on the machine that made this page) and its report. Regenerate it with"
  echo
  echo "    bash scripts/results.sh"
  echo
  echo "Every number below is measured; the verdict rule is stated in the report's Protocol section, and every run's"
  echo "own numbers (variant, network, seed, and the run's count, median and mean of each error) are in"
  echo "[results/per-run.csv](results/per-run.csv), so each paired check can be recomputed."
  echo
  # The discussion is written by hand from the numbers below; check it after every regeneration.
  cat "$root/docs/results-discussion.md"
  sed -e '1d' -e 's|](figures/|](results/|g' -e "s|Sweep folder \`[^\`]*\`|Sweep folder \`out/thesis\`|" -e "s|$root/||g" \
    "$out/report.md"
  echo
  echo "# Beyond the thesis"
  echo
  # Written by hand from the generated part after it; check it after every regeneration.
  cat "$root/docs/results-beyond-discussion.md"
  echo
  cat "$beyond/beyond.md"
} > "$root/docs/results.md"
echo "wrote $root/docs/results.md and $root/docs/results/"
