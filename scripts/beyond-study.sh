#!/usr/bin/env bash
# Beyond the thesis: the hypotheses of the new components, the walls in the ball's predictions and
# the best variant U against T, in the thesis world and in realism-all, and what each variant
# costs. Writes OUT_DIR/beyond.md, the generated part of docs/results.md's "Beyond the thesis"
# (scripts/results.sh runs this script and puts it there), and its figures under
# docs/results/beyond/.
# Usage: scripts/beyond-study.sh [SEEDS] [DURATION_S] [OUT_DIR]   (defaults 20, 180, out/beyond)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seeds="${1:-20}"
duration="${2:-180}"
out="${3:-$root/out/beyond}"
bash "$root/scripts/build.sh"
wmsim="${WMSIM_BUILD_DIR:-$root/build}/sim/wmsim"
# Every ball variant (for the walls), the baselines of the hypotheses, the new variants and U.
thesis_variants=O,P,R,S,SB,SC,SD,T,SV,SBO,SI,SX,SR,TK,TE,U
# In realism-all: the physical ball's hypothesis (SV against SI), the EKF localizer (TE) and U against T.
realism_variants=S,SC,T,SV,SI,TE,U

start=$(date +%s)
# The walls as an axis: the hypotheses are judged with them on for every variant (one factor at a
# time); off against on measures them.
swept="$("$wmsim" sweep --variants "$thesis_variants" --networks good,medium,bad --seeds "$seeds" --duration "$duration" \
  --grid estimators.ball_walls=off,on --record samples --out "$out/thesis")"
swept+=$'\n'"$("$wmsim" sweep --scenarios "$root/scenarios/realism-all.yaml" --variants "$realism_variants" --networks good,medium,bad \
  --seeds "$seeds" --duration "$duration" --grid estimators.ball_walls=on --record samples --out "$out/realism-all")"
took=$(( $(date +%s) - start ))
# The page quotes the wall time of the sweeps that made every run; resumed ones keep it.
source "$root/scripts/study-doc.sh"
kept="$(kept_wall_seconds "$out" "$took" "$swept")"
took="${kept:-$took}"
"$wmsim" report "$out/thesis" --where estimators.ball_walls=on >/dev/null
"$wmsim" report "$out/realism-all" >/dev/null  # one cell: realism-all, walls on

figs="$root/docs/results/beyond"
rm -rf "$figs"
mkdir -p "$figs/thesis" "$figs/realism-all"
cp "$out"/thesis/figures/*estimators.ball_walls=on*.png "$figs/thesis/"
cp "$out"/realism-all/figures/*.png "$figs/realism-all/"
per_run_csv "$out/thesis" > "$figs/thesis/per-run.csv"
per_run_csv "$out/realism-all" > "$figs/realism-all/per-run.csv"

# section REPORT WORLD: the report's consistency and Beyond sections, one heading level down, the
# figure links pointing at docs/results/beyond/WORLD.
section() {
  sed -n '/^## Consistency of the reported covariances/,/^## Summary tables/p' "$1" | sed -e '$d' \
    -e 's/^## Beyond the thesis$/### The hypotheses and the best variant/' -e 's/^## /### /' -e 's/^### Hypothesis/#### Hypothesis/' \
    -e 's/^### The best variant/#### The best variant/' -e 's/^### The walls/#### The walls/' \
    -e "s|](figures/|](results/beyond/$2/|g"
}

# The cost of each variant: a run of the thesis scenario, alone on one core, at record level
# summary (what a sweep does); three rounds over all the variants, and each variant's fastest run
# (the least disturbed by anything else on the machine, spread over the variants alike);
# real-time factor = simulated / wall seconds.
cost_rows() {
  local v wall k
  declare -A best=()
  for k in 1 2 3; do
    for v in ${thesis_variants//,/ }; do
      rm -rf "$out/cost"
      /usr/bin/time -f %e -o "$out/cost.time" taskset -c 0 "$wmsim" run --variant "$v" --network medium --seed 1 \
        --duration "$duration" --record summary --out "$out/cost" >/dev/null
      wall=$(tail -1 "$out/cost.time")
      best[$v]=$(awk -v a="${best[$v]:-}" -v b="$wall" 'BEGIN { print (a == "" || b < a) ? b : a }')
    done
  done
  for v in ${thesis_variants//,/ }; do
    awk -v v="$v" -v w="${best[$v]}" -v d="$duration" 'BEGIN { printf "| %s | %.2f | %.0fx |\n", v, w, d / w }'
  done
  rm -rf "$out/cost" "$out/cost.time"
}

{
  echo "The beyond-the-thesis sweeps ($seeds seeds x ${duration} s, networks good, medium and bad, record level samples;"
  echo "$(nproc) worker processes, ${took} s of wall time on the machine that made this page). Regenerate with"
  echo
  echo "    bash scripts/results.sh   # or, for this part alone: bash scripts/beyond-study.sh"
  echo
  echo "Every run's own numbers (cell, variant, network, seed, and the run's count, median and mean of each error) are in"
  echo "[results/beyond/thesis/per-run.csv](results/beyond/thesis/per-run.csv) and"
  echo "[results/beyond/realism-all/per-run.csv](results/beyond/realism-all/per-run.csv)."
  echo
  echo "### What each variant costs"
  echo
  echo "A ${duration} s run of the thesis scenario (network medium, seed 1, record level summary), alone on one core"
  echo "(\`taskset -c 0\`), timed with \`/usr/bin/time\`, the fastest of three rounds over all the variants; the real-time factor is simulated over wall"
  echo "seconds."
  echo
  echo "| variant | wall s | real time x |"
  echo "|---|--:|--:|"
  cost_rows
  echo
  echo "## Beyond the thesis: the thesis world"
  echo
  echo "Every variant with the walls on (\`--where estimators.ball_walls=on\`), the walls table comparing both cells."
  echo
  section "$out/thesis/report-estimators.ball_walls=on.md" thesis
  echo "## Beyond the thesis: realism-all"
  echo
  echo "The same rule in the realistic world (physical ball, wheel odometry, robot dynamics)."
  echo
  section "$out/realism-all/report.md" realism-all
} > "$out/beyond.md"
echo "wrote $out/beyond.md and $figs/"
