#!/usr/bin/env bash
# The thesis's findings over the world's unstated parameters: a Latin hypercube (`--design
# lhs:POINTS`, design seed 1) over the network's dwell time, latencies, losses and link sharing,
# the vision's miss rate and range, the compass noise and the team's size, every other key at the
# thesis scenario's value (the estimators keep their own assumptions: a world point that changes
# the vision range changes what the world does, not what the estimators assume). Seeds 1..SEEDS
# of DURATION_S s per point.
#
# Two sweeps of the one design: the seven variants that findings 1-4 and 6-8 judge on the good
# network only, and R, S and T (findings 5 and 9 judge them on every network) on all three;
# `wmsim report OUT/good --robustness OUT/networks` pools them and judges every finding at every
# point, the false discovery rate controlled over all the points' hypotheses together
# (Benjamini-Hochberg). Then OUT/good/report.md holds the section "The findings across worlds",
# its figures in OUT/good/figures/worlds-*.png, and docs/worlds.md that section under the
# hand-written discussion above its marker, its figures in docs/worlds/.
#
# Usage: scripts/worlds-study.sh [POINTS] [SEEDS] [DURATION_S] [OUT_DIR]   (defaults 30, 10, 180, out/worlds)
# With WMSIM_SLURM=1 the two sweeps are submitted with --slurm (extra sbatch options in
# WMSIM_SLURM_OPTIONS); the script waits for their collect jobs, then writes the report.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
points="${1:-30}"
seeds="${2:-10}"
duration="${3:-180}"
out="${4:-$root/out/worlds}"
bash "$root/scripts/build.sh"
wmsim="${WMSIM_BUILD_DIR:-$root/build}/sim/wmsim"

# The world's parameters the thesis leaves unstated, and their ranges (the thesis scenario's value
# inside each). The team: two robots, the thesis's three, or five (its three and two more).
two='[{name: alpha, start: [-2, 0, 0]}, {name: beta, start: [1, 1.5, -1.5707963267948966]}]'
three='[{name: alpha, start: [-2, 0, 0]}, {name: beta, start: [1, 1.5, -1.5707963267948966]}, {name: gamma, start: [1, -1.5, 1.5707963267948966]}]'
five='[{name: alpha, start: [-2, 0, 0]}, {name: beta, start: [1, 1.5, -1.5707963267948966]}, {name: gamma, start: [1, -1.5, 1.5707963267948966]}, {name: delta, start: [-3, 2, 0]}, {name: epsilon, start: [3, -2, 3.141592653589793]}]'
ranges=(
  network.mean_bad_dwell=0.25:4
  network.links=shared,per_link
  network.good.latency_mean=0.025:0.08
  network.good.loss=0:0.2
  network.bad.latency_mean=0.2:0.8
  network.bad.loss=0.3:0.95
  sensors.vision.miss_probability=0:0.3
  sensors.vision.range=2.5:6
  sensors.compass.sigma=0.01:0.2
  "robots.team=$two,$three,$five"
)
args=(--design "lhs:$points" --design-seed 1 --seeds "$seeds" --duration "$duration")
for r in "${ranges[@]}"; do args+=(--range "$r"); done
slurm=()
if [[ "${WMSIM_SLURM:-0}" == 1 ]]; then
  slurm=(--slurm)
  # shellcheck disable=SC2206
  slurm+=(${WMSIM_SLURM_OPTIONS:-})
fi

start=$(date +%s)
swept="$("$wmsim" sweep --variants O,P,Q,RB,SB,SC,SD --networks good "${args[@]}" "${slurm[@]}" --out "$out/good")"
echo "$swept"
swept+=$'\n'"$("$wmsim" sweep --variants R,S,T --networks good,medium,bad "${args[@]}" "${slurm[@]}" --out "$out/networks")"
echo "$swept" | tail -1
if [[ ${#slurm[@]} -gt 0 ]]; then
  deadline=$(( $(date +%s) + ${WMSIM_SLURM_WAIT:-21600} ))
  for d in "$out/good" "$out/networks"; do
    # The status is read whole before grep looks at it (grep -q on a pipe could close it early).
    until status="$("$wmsim" sweep "$d" --status)" && grep -q '^  summary.csv: written' <<<"$status"; do
      if (( $(date +%s) > deadline )); then
        "$wmsim" sweep "$d" --status
        echo "worlds study: $d has no summary.csv yet; see $d/slurm/*.log, then run this script again" >&2
        exit 1
      fi
      sleep 20
    done
  done
fi
took=$(( $(date +%s) - start ))
rm -f "$out"/good/figures/worlds-*.png  # an earlier report's figures: only this report's are kept
"$wmsim" report "$out/good" --robustness "$out/networks"
# The wall time of sweeps that ran every run now (not of a resumed or Slurm one) is kept beside them.
if [[ ${#slurm[@]} -eq 0 ]] && [[ "$(grep -c '(0 done before' <<<"$swept")" == 2 ]]; then
  echo "$took" > "$out/wall-seconds"
fi
echo "worlds study: this call took ${took} s of wall time on $(nproc) cores" \
  "(the sweeps that made every run: $(cat "$out/wall-seconds" 2>/dev/null || echo unknown) s); report in $out/good/report.md"

# docs/worlds.md: the report's Protocol and its section, with their figures and worlds.csv.
figs="$root/docs/worlds"
rm -rf "$figs"
mkdir -p "$figs"
cp "$out"/good/figures/worlds-*.png "$figs/" 2>/dev/null || true
cp "$out/good/worlds.csv" "$figs/worlds.csv"
source "$root/scripts/study-doc.sh"
{
  echo
  echo "The two sweeps of \`bash scripts/worlds-study.sh ${points} ${seeds} ${duration}\` ($points points x $seeds seeds x ${duration} s;"
  echo "$(nproc) worker processes, $(cat "$out/wall-seconds" 2>/dev/null || echo "${took}") s of wall time on the machine that made this page),"
  echo "judged by the rule of docs/cli.md (\"wmsim report\"), the false discovery rate controlled over every point."
  echo
  sed -n '/^## Protocol/,$p' "$out/good/report.md" | sed -e 's|](figures/|](worlds/|g' -e "s|$root/||g" \
    -e 's|`worlds.csv`|[worlds/worlds.csv](worlds/worlds.csv)|'
} | write_doc "$root/docs/worlds.md" "<!-- generated by scripts/worlds-study.sh below this line -->" \
  "The thesis's findings across worlds"
echo "wrote $root/docs/worlds.md and $root/docs/worlds/"
