#!/usr/bin/env bash
# The mismatch study: every thesis variant and U on the thesis world and on the mismatch worlds,
# where the world's sensors or network differ from what the estimators assume (the estimators'
# sensor model and sizes stay the thesis's), on the three networks, as one sweep with the world as
# an axis (--scenarios); each thesis finding rechecked in every world; the write-up docs/mismatch.md.
# Usage: scripts/mismatch-study.sh [SEEDS] [DURATION_S] [OUT_DIR]   (defaults 20, 180, out/mismatch)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seeds="${1:-20}"
duration="${2:-180}"
out="${3:-$root/out/mismatch}"
bash "$root/scripts/build.sh"
wmsim="${WMSIM_BUILD_DIR:-$root/build}/sim/wmsim"
worlds=(thesis mismatch-vision-2x mismatch-vision-half mismatch-vision-outliers mismatch-compass-bias
  mismatch-odometry-scale mismatch-network-slow)
variants=(O P Q R RB S SB SC SD T U)
shown=(P S T U)

scenarios=""
for w in "${worlds[@]}"; do scenarios+="${scenarios:+,}$root/scenarios/$w.yaml"; done
start=$(date +%s)
swept="$("$wmsim" sweep --scenarios "$scenarios" --variants "$(IFS=,; echo "${variants[*]}")" \
  --networks good,medium,bad --seeds "$seeds" --duration "$duration" --record samples --out "$out")"
took=$(( $(date +%s) - start ))
echo "$swept"
source "$root/scripts/study-doc.sh"
kept="$(kept_wall_seconds "$out" "$took" "$swept")"
took="${kept:-$took}"
for w in "${worlds[@]}"; do "$wmsim" report "$out" --where "scenario=$w" >/dev/null; done

figs="$root/docs/mismatch"
mkdir -p "$figs"
for w in "${worlds[@]:1}"; do
  for v in T U; do
    png=$("$wmsim" compare "$out" "$v" "$v" --where scenario=thesis --against-where "scenario=$w" | sed 's/^wmsim compare: //')
    cp "$png" "$figs/$v-thesis-vs-$w.png"
  done
done

# The per-run numbers behind every table: each run's summary.csv rows with its world and seed.
{
  echo "scenario,variant,network,seed,target_kind,quantity,n,median,mean"
  for w in "${worlds[@]}"; do
    for run in "$out/runs/scenario=$w"/*/; do
      name=$(basename "$run")  # VARIANT-NETWORK-SEED
      awk -F, -v w="$w" -v r="$name" 'NR > 1 { split(r, p, "-"); print w "," $1 "," $2 "," p[3] "," $3 "," $4 "," $5 "," $8 "," $11 }' \
        "$run/summary.csv"
    done
  done
} > "$figs/per-run.csv"

doc="$root/docs/mismatch.md"
{
  cat <<MD

## The study

In the thesis world every estimator is told the very noise the simulator draws. Each mismatch
world changes one thing about the world that the estimators are not told (their
\`estimators.sensor_model\`, their history and every other parameter stay the thesis's
defaults; the shipped scenarios say exactly what changes):

| world | what the world does that the estimators do not assume |
|---|---|
| \`thesis\` | nothing: the estimators' sensor model is the world's |
| \`mismatch-vision-2x\` | vision noise with twice the standard deviation |
| \`mismatch-vision-half\` | vision noise with half the standard deviation |
| \`mismatch-vision-outliers\` | heavy tails: 3 % of detections have ten times the noise |
| \`mismatch-compass-bias\` | the compass reads 0.05 rad too far counter-clockwise |
| \`mismatch-odometry-scale\` | odometry reads every distance 3 % too long |
| \`mismatch-network-slow\` | three times the latency in both network states, beyond the estimators' 0.48 s history |

All ten thesis variants and U (docs/thesis.md §5; U in docs/results.md), networks good / medium /
bad, ${seeds} seeds of ${duration} s per cell ($(nproc) worker processes, ${took} s of wall time on the
machine that made this page). Every number is a median (or a mean, where the table says so) over
all robots, seeds and 30 ms samples (the sweep's pooled summary.csv, exact: every run kept its
samples); verdicts are the report's (its Protocol section states the rule: paired signed-rank tests against a 2 % margin, Holm over each report's family), one report per world
(\`wmsim report DIR --where scenario=WORLD\`). Every run's own numbers are in
[mismatch/per-run.csv](mismatch/per-run.csv) (world, variant, network, seed, and the run's count,
median and mean of each error), so each cell and each paired check can be recomputed.

Regenerate everything (figures included) with:

    bash scripts/mismatch-study.sh ${seeds} ${duration}

## The thesis's findings in each world

MD
  printf '| finding |'; for w in "${worlds[@]}"; do printf ' %s |' "${w#mismatch-}"; done; echo
  printf '|---|'; for w in "${worlds[@]}"; do printf -- '---|'; done; echo
  for f in 1 2 3 4 5 6 7 8 9; do
    label=$(grep -m1 "^| $f | " "$out/report-scenario=thesis.md" | awk -F'|' '{ gsub(/^ +| +$/, "", $3); print $3 }')
    printf '| %s (%s) |' "$f" "$label"
    for w in "${worlds[@]}"; do
      v=$(grep -m1 "^| $f | " "$out/report-scenario=$w.md" | awk -F'|' '{ gsub(/^ +| +$/, "", $4); print $4 }')
      printf ' %s |' "$v"
    done
    echo
  done
  echo
  for spec in "median:self pose" "median:teammate pose" "median:ball position" "median:ball velocity" \
              "mean:self pose" "mean:ball position"; do
    IFS=: read -r stat q <<< "$spec"
    set -- $q
    unit="$(quantity_unit "$2")"
    echo "## ${stat^} $1 $2 error ($unit)"
    echo
    world_table "$out/summary.csv" "$stat" "$1" "$2" "${shown[*]}" "${worlds[*]}" mismatch-
    echo
  done
  echo "## Figures"
  echo
  echo "Each figure sets T or U in the thesis world (left box of each pair) against the same variant"
  echo "in a mismatch world (right box), on the three networks."
  echo
  for w in "${worlds[@]:1}"; do
    for v in T U; do
      echo "- [$v: thesis vs ${w#mismatch-}](mismatch/$v-thesis-vs-$w.png)"
    done
  done
  echo
} | write_doc "$doc" "<!-- Everything below is generated by scripts/mismatch-study.sh. -->" \
  "When the world is not what the estimators assume"
echo "wrote $doc and $figs/"
