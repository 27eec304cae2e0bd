#!/usr/bin/env bash
# The robustness of the thesis's verdicts to what the thesis leaves unstated: each parameter below
# is varied one at a time over its range, every other at the shipped scenario's value, and the
# nine findings are judged at every value by the report's rule (paired per-seed medians, sign-test
# interval; seeds 1..SEEDS of DURATION_S s of the thesis scenario).
#
# Two one-at-a-time sweeps of the same design: the seven variants that findings 1-4 and 6-8 judge
# on the good network only, and R, S and T (findings 5 and 9 judge them on every network) on all
# three; `wmsim report OUT/good --robustness OUT/networks` pools them. Then OUT/good/report.md
# holds the findings at the baseline and the section "Robustness of the verdicts", its figures in
# OUT/good/figures/robustness-*.png.
#
# Then docs/robustness.md: that section, under the hand-written discussion above its marker, with
# its figures in docs/robustness/.
#
# Usage: scripts/robustness-study.sh [SEEDS] [DURATION_S] [OUT_DIR]   (defaults 20, 180, out/robustness)
# With WMSIM_SLURM=1 the two sweeps are submitted with --slurm (extra sbatch options in
# WMSIM_SLURM_OPTIONS, e.g. "--slurm-option=--partition=short"); the script waits for their
# collect jobs, then writes the report.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seeds="${1:-20}"
duration="${2:-180}"
out="${3:-$root/out/robustness}"
bash "$root/scripts/build.sh"
wmsim="${WMSIM_BUILD_DIR:-$root/build}/sim/wmsim"

# The parameters the thesis does not state, and their ranges (the shipped value is the baseline;
# --vary adds it when a list lacks it). Particle counts span 1/4 to 5x the default or more; noise
# intensities and sigmas a factor 4 per step; the recovery rates include 0 (no recovery).
vary=(
  estimators.ball_pf.particles=25,50,100,200,400,1000
  estimators.ball_pf.process_noise=0.04,0.16,0.64,2.56
  estimators.ball_pf.unseen_inside_weight=0.1,0.3,0.6,1
  estimators.ball_kf.process_noise=0.01,0.04,0.16,0.64,2.56
  estimators.ball_kf.measurement_sigma=0.025,0.05,0.1,0.2,0.4
  estimators.pose_pf.particles=50,150,600
  estimators.pose_twist_pf.particles=50,100,200,400,800
  estimators.teammate_pf.particles=10,25,50,100,200
  estimators.history.max_count=2,4,8,16,32
  estimators.pose_pf.recovery.slow_rate=0,0.001,0.01
  estimators.pose_twist_pf.recovery.slow_rate=0,0.001,0.01
  estimators.ball_pf.recovery.slow_rate=0,0.001,0.01
  estimators.teammate_pf.recovery.slow_rate=0,0.001,0.01
)
args=(--seeds "$seeds" --duration "$duration")
for v in "${vary[@]}"; do args+=(--vary "$v"); done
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
  # The collect job writes summary.csv last; --status says when. A collect job that fails (a task
  # failed or was cancelled) writes none: give up after WMSIM_SLURM_WAIT seconds (default 6 h).
  deadline=$(( $(date +%s) + ${WMSIM_SLURM_WAIT:-21600} ))
  for d in "$out/good" "$out/networks"; do
    # The status is read whole before grep looks at it (grep -q on a pipe could close it early).
    until status="$("$wmsim" sweep "$d" --status)" && grep -q '^  summary.csv: written' <<<"$status"; do
      if (( $(date +%s) > deadline )); then
        "$wmsim" sweep "$d" --status
        echo "robustness study: $d has no summary.csv yet; see $d/slurm/*.log, then run this script again" >&2
        exit 1
      fi
      sleep 20
    done
  done
fi
took=$(( $(date +%s) - start ))
"$wmsim" report "$out/good" --robustness "$out/networks"
# The wall time of sweeps that ran every run now (not of a resumed or Slurm one) is kept beside them.
if [[ ${#slurm[@]} -eq 0 ]] && [[ "$(grep -c '(0 done before' <<<"$swept")" == 2 ]]; then
  echo "$took" > "$out/wall-seconds"
fi
echo "robustness study: this call took ${took} s of wall time on $(nproc) cores" \
  "(the sweeps that made every run: $(cat "$out/wall-seconds" 2>/dev/null || echo unknown) s); report in $out/good/report.md"

# docs/robustness.md: the section and its figures, one heading level up.
figs="$root/docs/robustness"
rm -rf "$figs"
mkdir -p "$figs"
cp "$out"/good/figures/robustness-*.png "$figs/" 2>/dev/null || true
source "$root/scripts/study-doc.sh"
{
  echo
  echo "The one-at-a-time sweeps of \`bash scripts/robustness-study.sh ${seeds} ${duration}\` ($seeds seeds x ${duration} s of the thesis"
  echo "scenario per value; $(nproc) worker processes, $(cat "$out/wall-seconds" 2>/dev/null || echo "${took}") s of wall time on the machine that made this"
  echo "page), judged by the rule of docs/cli.md (\"wmsim report\"): each cell of the design is a family of its own."
  echo
  sed -n '/^## Robustness of the verdicts/,/^## Consistency of the reported covariances/p' "$out/good/report.md" | sed -e '1d' -e '$d' \
    -e 's/^### /## /' -e 's|](figures/|](robustness/|g' -e "s|$root/||g"
} | write_doc "$root/docs/robustness.md" "<!-- generated by scripts/robustness-study.sh below this line -->" \
  "Robustness of the verdicts to the parameters the thesis does not state"
echo "wrote $root/docs/robustness.md and $root/docs/robustness/"
