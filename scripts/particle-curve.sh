#!/usr/bin/env bash
# Accuracy against cost of the particle counts (docs/performance.md): variant T on the thesis
# scenario, network medium, one filter's count varied at a time (the others at their defaults).
# Accuracy: the median error pooled over tuning seeds 1001..1000+SEEDS of 180 s runs (the tuning
# split of docs/tuning.md: no evaluation seed chooses a default), and the range of the per-seed
# medians. Cost: the CPU time (user + system) of one 180 s run of seed 1001, least of three
# (CPU time rather than wall time: steadier on a shared machine), and, where valgrind is
# installed, the instructions of a 20 s run counted by callgrind, which do not vary at all.
# Writes docs/performance_particles.csv and, with gnuplot, docs/performance_particles.png.
# Usage: scripts/particle-curve.sh [SEEDS] [OUT_DIR]   (defaults: 10, out/particle-curve)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seeds="${1:-10}"
out="${2:-$root/out/particle-curve}"
bash "$root/scripts/build.sh"
wmsim="${WMSIM_BUILD_DIR:-$root/build}/sim/wmsim"
mkdir -p "$out"
csv="$root/docs/performance_particles.csv"
counts="25 50 100 200 400"
first=1001
last=$((first + seeds - 1))
if (( seeds < 1 || last > 1100 )); then echo "particle curve: the tuning split is seeds 1001-1100; $seeds seeds do not fit" >&2; exit 2; fi

# median of quantity Q of target kind K in a summary.csv
median() { awk -F, -v k="$2" -v q="$3" '$3 == k && $4 == q { print $8 }' "$1"; }

echo "filter,particles,seeds,self_pose_m,self_pose_range_m,ball_position_m,ball_position_range_m,teammate_pose_m,teammate_pose_range_m,cpu_s_per_180s_run,instructions_per_20s_run" > "$csv.partial"
for filter in pose_twist_pf ball_pf teammate_pf; do
  for n in $counts; do
    dir="$out/$filter-$n"
    "$wmsim" sweep --variants T --networks medium --seeds "$first-$last" --set "estimators.$filter.particles=$n" --record samples \
      --out "$dir" >"$dir.log" 2>&1 || { cat "$dir.log"; exit 1; }
    row="$filter,$n,$seeds"
    for target in "self pose" "ball position" "teammate pose"; do
      set -- $target
      pooled=$(median "$dir/summary.csv" "$1" "$2")
      range=$(for s in $(seq "$first" "$last"); do median "$dir/runs/T-medium-$s/summary.csv" "$1" "$2"; done |
        sort -g | awk 'NR == 1 { lo = $1 } { hi = $1 } END { printf "%.4f", hi - lo }')
      row="$row,$pooled,$range"
    done
    best=""
    for rep in 1 2 3; do
      cpu=$( { /usr/bin/time -f "%U %S" "$wmsim" run --variant T --network medium --seed "$first" \
        --set "estimators.$filter.particles=$n" --record summary --out "$out/timing" >/dev/null; } 2>&1 |
        awk '{ print $1 + $2 }')
      best=$(echo "$cpu" "${best:-$cpu}" | awk '{ print ($1 < $2) ? $1 : $2 }')
    done
    row="$row,$(printf '%.3f' "$best")"
    instructions=""
    if command -v valgrind >/dev/null; then
      instructions=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "$wmsim" run --variant T --network medium \
        --seed "$first" --duration 20 --set "estimators.$filter.particles=$n" --record summary --out "$out/timing" 2>&1 |
        awk '/Collected/ { print $NF }')
    fi
    row="$row,$instructions"
    echo "$row" >> "$csv.partial"
    echo "$row"
  done
done
mv "$csv.partial" "$csv"
(cd "$root" && gnuplot docs/performance_particles.gp)
echo "wrote $csv and docs/performance_particles.png"
