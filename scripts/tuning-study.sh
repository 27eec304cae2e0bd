#!/usr/bin/env bash
# The tuning study: every tuned default re-derived on the tuning split (seeds 1001 on, never an
# evaluation seed: every study evaluates on seeds 1..N), with the same search budget for
# competing components: each gets a 3 x 3 grid over two of its keys (the shipped value in the
# middle where it can be), SEEDS seeds of DURATION_S s of the thesis scenario (the opponent
# tracker: scenarios/match.yaml) on the medium network. Writes docs/tuning.md below its
# hand-written log of every default, with each grid's numbers and docs/tuning/per-run.csv.
#
# Particle counts are not searched: they are a choice of cost (the accuracy-versus-cost curve of
# docs/performance.md), and more particles always look better on an error objective.
#
# The objective of a component is the median, over the tuning seeds, of each run's median error
# of what it estimates (own pose, ball position, teammate pose; the opponent tracker: GOSPA). A
# grid point beats the shipped default only by more than the margin of the reports (2 % of the
# default's objective); otherwise the default stays.
#
# Usage: scripts/tuning-study.sh [SEEDS] [DURATION_S] [OUT_DIR]   (defaults 10, 180, out/tuning)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seeds="${1:-10}"
duration="${2:-180}"
out="${3:-$root/out/tuning}"
bash "$root/scripts/build.sh"
wmsim="${WMSIM_BUILD_DIR:-$root/build}/sim/wmsim"
first=1001
last=$((first + seeds - 1))
if (( last > 1100 )); then echo "tuning study: the tuning split is seeds 1001-1100; $seeds seeds do not fit" >&2; exit 2; fi
margin=0.02

# NAME|VARIANT|SCENARIO|TARGET_KIND QUANTITY|KEY1=V1,V2,V3|KEY2=V1,V2,V3|EXTRA --set (or empty)
studies=(
  "pose_twist_pf|T|thesis|self pose|estimators.pose_twist_pf.alpha=1,2,4|estimators.pose_twist_pf.linear_acceleration_sigma=1,2,4|"
  "pose_twist_ekf|TE|thesis|self pose|estimators.pose_twist_ekf.linear_acceleration_sigma=0.5,1,2|estimators.pose_twist_ekf.vision_weight=0.25,0.5,1|"
  "oosm_pf|S|thesis|ball position|estimators.ball_pf.process_noise=0.16,0.64,2.56|estimators.ball_pf.observer_variance=0.003,0.01,0.03|"
  "oosm_kf_vision|SV|thesis|ball position|estimators.ball_kf.process_noise=0.04,0.16,0.64|estimators.ball_kf.observer_variance=0.001,0.003,0.01|"
  "oosm_imm|SI|thesis|ball position|estimators.ball_imm.q_kick=20,80,320|estimators.ball_imm.rate_to_kick=0.03,0.1,0.5|"
  "ci_kf|SX|thesis|ball position|estimators.ball_kf.process_noise=0.04,0.16,0.64|estimators.ball_kf.observer_variance=0.001,0.003,0.01|"
  "vision_pf|T|thesis|teammate pose|estimators.teammate_pf.linear_acceleration_sigma=0.5,1,2|estimators.teammate_pf.broadcast_sigma_xy=0.015,0.03,0.06|"
  "history|T|thesis|teammate pose|estimators.history.max_count=8,16,32|estimators.history.max_age=0.5,1,2|"
  "gnn_shared|T|match|opponents gospa|estimators.opponent_tracker.process_noise=0.5,2,8|estimators.opponent_tracker.delete_misses=3,6,12|estimators.opponent_tracker.use_teammates=true"
  "gnn_own|T|match|opponents gospa|estimators.opponent_tracker.process_noise=0.5,2,8|estimators.opponent_tracker.delete_misses=3,6,12|estimators.opponent_tracker.use_teammates=false"
)

start=$(date +%s)
swept=""
for s in "${studies[@]}"; do
  IFS='|' read -r name variant world _ k1 k2 extra <<< "$s"
  args=(--variants "$variant" --networks medium --seeds "$first-$last" --duration "$duration" --grid "$k1" --grid "$k2"
    --record summary --out "$out/$name")
  [[ -n "$extra" ]] && args+=(--set "$extra")
  swept+="$("$wmsim" sweep "$root/scenarios/$world.yaml" "${args[@]}")"$'\n'
done
source "$root/scripts/study-doc.sh"
kept="$(kept_wall_seconds "$out" "$(( $(date +%s) - start ))" "$swept")"
wall="${kept:+$kept s of wall time for all of them}"
wall="${wall:-the wall time not recorded (the runs were resumed)}"
mkdir -p "$root/docs/tuning"
{
  echo "study,$(per_run_csv "$out/${studies[0]%%|*}" | head -1)"
  for s in "${studies[@]}"; do
    name="${s%%|*}"
    per_run_csv "$out/$name" | tail -n +2 | sed "s/^/$name,/"
  done
} > "$root/docs/tuning/per-run.csv"

# default_of WORLD VARIANT KEY: the value of KEY (a dotted path) in the fully resolved scenario.
default_of() {
  "$wmsim" validate "$root/scenarios/$1.yaml" --variant "$2" | awk -v key="$3" '
    {
      line = $0; sub(/ +#.*/, "", line)
      if (line !~ /^ *[A-Za-z_0-9]+:/) next
      match(line, /^ */); depth = RLENGTH / 2
      k = line; sub(/^ */, "", k); v = k; sub(/:.*/, "", k); sub(/^[^:]*: */, "", v)
      path[depth] = k; full = path[0]
      for (i = 1; i <= depth; i++) full = full "." path[i]
      if (full == key && !found) { print v; found = 1 }  # no exit: the writer must not see a closed pipe
    }'
}

# Awk functions shared by the tables: sort a[1..n] in increasing numeric order, and its median.
awk_median='
  function isort(a, n,   i, j, t) {
    for (i = 2; i <= n; i++) { t = a[i]; j = i - 1; while (j > 0 && a[j] + 0 > t + 0) { a[j + 1] = a[j]; j-- } a[j + 1] = t }
  }
  function median(a, n) { isort(a, n); return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2 }'

# cell_median NAME KIND QUANTITY CELL: the median over the seeds of the per-run medians in one cell.
cell_median() {
  awk -F, -v name="$1" -v kind="$2" -v q="$3" -v cell="$4" "$awk_median"'
    NR > 1 && $1 == name && $2 == cell && $6 == kind && $7 == q { v[++n] = $9 }
    END { if (n) printf "%.6f", median(v, n) }' "$root/docs/tuning/per-run.csv"
}

# The second quantity shown beside each objective, which a change must not trade away unseen.
second_of() {
  case "$1" in
    "self pose") echo "self twist" ;;
    "ball position") echo "ball velocity" ;;
    "teammate pose") echo "teammate twist" ;;
    *) echo "opponents cardinality_error" ;;
  esac
}

# grid_table NAME KIND QUANTITY KEY1 KEY2 DEFAULT1 DEFAULT2 RESULT: the objective at each grid point
# (the median over seeds of the per-run medians; a row per KEY1 value, a column per KEY2 value),
# and "BEST1 BEST2 BEST DEFAULT" written to the file RESULT.
grid_table() {
  # The cell column is "k1=v1;k2=v2".
  awk -F, -v name="$1" -v kind="$2" -v q="$3" -v k1="$4" -v k2="$5" -v d1="$6" -v d2="$7" -v result="$8" \
    "$awk_median"'
    NR > 1 && $1 == name && $6 == kind && $7 == q {
      split($2, c, ";"); v1 = c[1]; sub("^" k1 "=", "", v1); v2 = c[2]; sub("^" k2 "=", "", v2)
      key = v1 SUBSEP v2; count[key]++; vals[key, count[key]] = $9; seen1[v1] = 1; seen2[v2] = 1
    }
    END {
      n1 = 0; for (v in seen1) l1[++n1] = v; n2 = 0; for (v in seen2) l2[++n2] = v
      isort(l1, n1); isort(l2, n2)
      printf "| %s \\ %s |", k1, k2; for (j = 1; j <= n2; j++) printf " %s |", l2[j]; print ""
      printf "|---|"; for (j = 1; j <= n2; j++) printf "--:|"; print ""
      best = ""; bv = 0
      for (i = 1; i <= n1; i++) {
        printf "| %s |", l1[i]
        for (j = 1; j <= n2; j++) {
          key = l1[i] SUBSEP l2[j]; n = count[key]
          delete a; for (k = 1; k <= n; k++) a[k] = vals[key, k]
          m = median(a, n)
          is_default = l1[i] + 0 == d1 + 0 && l2[j] + 0 == d2 + 0
          mark = is_default ? "**" : ""
          printf " %s%.4f%s |", mark, m, mark
          if (best == "" || m < bv) { best = l1[i] " " l2[j]; bv = m }
          if (is_default) dv = m
        }
        print ""
      }
      printf "%s %.6f %.6f\n", best, bv, dv > result
    }' "$root/docs/tuning/per-run.csv"
}

{
  cat <<MD

## The re-derivation on the tuning split

Each component's grid, ${seeds} tuning seeds (${first}-${last}) x ${duration} s on the medium network, $(nproc) worker
processes, ${wall} on the machine that made this page. Regenerate with

    bash scripts/tuning-study.sh ${seeds} ${duration}

Each cell is the median over the seeds of each run's median error (m, or m-equiv. for a pose); the
shipped default is in bold. The rule: a grid point replaces the default only if its objective is
lower by more than $(awk -v m="$margin" 'BEGIN { printf "%g", 100 * m }') % of the default's (the reports' margin); the
decision is in the last line under each grid. Every run's numbers are in
[tuning/per-run.csv](tuning/per-run.csv).

MD
  for s in "${studies[@]}"; do
    IFS='|' read -r name variant world target k1 k2 extra <<< "$s"
    set -- $target
    kind="$1" q="$2"
    v1="$(default_of "$world" "$variant" "${k1%%=*}")"
    v2="$(default_of "$world" "$variant" "${k2%%=*}")"
    echo "### ${name} (variant ${variant}, ${world} world${extra:+, $extra}): ${kind} ${q}"
    echo
    grid_table "$name" "$kind" "$q" "${k1%%=*}" "${k2%%=*}" "$v1" "$v2" "$out/best"
    echo
    read -r b1 b2 bv dv < "$out/best"
    second="$(second_of "$target")"
    set -- $second
    s_best="$(cell_median "$name" "$1" "$2" "${k1%%=*}=$b1;${k2%%=*}=$b2")"
    s_def="$(cell_median "$name" "$1" "$2" "${k1%%=*}=$v1;${k2%%=*}=$v2")"
    awk -v b1="$b1" -v b2="$b2" -v bv="$bv" -v dv="$dv" -v m="$margin" -v v1="$v1" -v v2="$v2" -v sq="$second" \
      -v sb="$s_best" -v sd="$s_def" 'BEGIN {
      if (bv < dv * (1 - m))
        printf "Lowest at %s, %s: %.4f against the default'"'"'s %.4f (%+.1f %%), beyond the margin: **the tuning split prefers it**", b1, b2, bv, dv, 100 * (bv / dv - 1)
      else
        printf "Lowest at %s, %s: %.4f against the default'"'"'s %.4f (%+.1f %%), within the margin: **the default (%s, %s) stands**", b1, b2, bv, dv, 100 * (bv / dv - 1), v1, v2
      if (sb != "" && sd != "" && sd + 0 > 0) printf " (%s there: %.4f against %.4f, %+.1f %%)", sq, sb, sd, 100 * (sb / sd - 1)
      print "."
    }'
    echo
  done
} | write_doc "$root/docs/tuning.md" "<!-- generated by scripts/tuning-study.sh below this line -->" \
  "How every default was chosen"
echo "wrote $root/docs/tuning.md and $root/docs/tuning/"
