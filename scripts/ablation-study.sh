#!/usr/bin/env bash
# U, part by part: what each of its three changes to T (the EKF localizer, the vision-noise OOSM
# Kalman ball filter, the walls in the ball's predictions) does alone and together, and T with
# enough ball particles that one more doubling changes its ball error by less than the reports'
# margin: the comparison at matched compute that U's claim needs. Writes docs/ablation.md below
# its hand-written part, with docs/ablation/per-run.csv.
#
# Two sweeps of variant T on the thesis world, networks good, medium and bad, seeds 1..SEEDS of
# DURATION_S s: the 2 x 2 x 2 factorial estimators.localization x estimators.ball x
# estimators.ball_walls (T, TE and U are three of its cells), and T's ball particle count from
# 100 to 1600. Each configuration's cost: one run of the medium network, seed 1, alone on one
# core, the fastest of two rounds.
#
# Usage: scripts/ablation-study.sh [SEEDS] [DURATION_S] [OUT_DIR]   (defaults 20, 180, out/ablation)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seeds="${1:-20}"
duration="${2:-180}"
out="${3:-$root/out/ablation}"
bash "$root/scripts/build.sh"
wmsim="${WMSIM_BUILD_DIR:-$root/build}/sim/wmsim"
counts=(100 200 400 800 1600)

start=$(date +%s)
swept="$("$wmsim" sweep --variants T --networks good,medium,bad --seeds "$seeds" --duration "$duration" \
  --grid estimators.localization=pose_twist_pf,pose_twist_ekf --grid estimators.ball=oosm_pf,oosm_kf_vision \
  --grid estimators.ball_walls=off,on --record summary --out "$out/parts")"
swept+=$'\n'"$("$wmsim" sweep --variants T --networks good,medium,bad --seeds "$seeds" --duration "$duration" \
  --grid "estimators.ball_pf.particles=$(IFS=,; echo "${counts[*]}")" --record summary --out "$out/particles")"
source "$root/scripts/study-doc.sh"
kept="$(kept_wall_seconds "$out" "$(( $(date +%s) - start ))" "$swept")"

# cost SET...: the fastest of two runs of T with these overrides (medium, seed 1), alone on core 0.
cost() {
  local best="" wall k args=()
  for s in "$@"; do args+=(--set "$s"); done
  for k in 1 2; do
    rm -rf "$out/cost"
    /usr/bin/time -f %e -o "$out/cost.time" taskset -c 0 "$wmsim" run --variant T --network medium --seed 1 \
      --duration "$duration" --record summary "${args[@]}" --out "$out/cost" >/dev/null
    wall=$(tail -1 "$out/cost.time")
    best=$(awk -v a="$best" -v b="$wall" 'BEGIN { print (a == "" || b < a) ? b : a }')
  done
  rm -rf "$out/cost" "$out/cost.time"
  echo "$best"
}
: > "$out/costs.csv"
for loc in pose_twist_pf pose_twist_ekf; do
  for ball in oosm_pf oosm_kf_vision; do
    for walls in off on; do
      c=$(cost "estimators.localization=$loc" "estimators.ball=$ball" "estimators.ball_walls=$walls")
      echo "parts,estimators.localization=$loc;estimators.ball=$ball;estimators.ball_walls=$walls,$c" >> "$out/costs.csv"
    done
  done
done
for n in "${counts[@]}"; do
  echo "particles,estimators.ball_pf.particles=$n,$(cost "estimators.ball_pf.particles=$n")" >> "$out/costs.csv"
done

mkdir -p "$root/docs/ablation"
{
  echo "study,$(per_run_csv "$out/parts" | head -1)"
  per_run_csv "$out/parts" | tail -n +2 | sed 's/^/parts,/'
  per_run_csv "$out/particles" | tail -n +2 | sed 's/^/particles,/'
} > "$root/docs/ablation/per-run.csv"

wall="${kept:+$kept s of wall time}"
wall="${wall:-the wall time not recorded (the runs were resumed)}"
{
  cat <<MD

## The numbers

Variant T with the overrides of each row, ${seeds} seeds x ${duration} s of the thesis world per network ($(nproc)
worker processes, ${wall} on the machine that made this page). Regenerate with

    bash scripts/ablation-study.sh ${seeds} ${duration}

Each cell: the median over the seeds of the per-seed ratio of the row's run median to T's (the
first row) on the same seed, in %, with its distribution-free 95 % interval (the sign-test
interval of the median; exact binomial), on the medium network. The last column is one run's
wall time alone on one core (medium network, seed 1, the fastest of two). Every run's numbers
are in [ablation/per-run.csv](ablation/per-run.csv).

MD
  python3 - "$root/docs/ablation/per-run.csv" "$out/costs.csv" "${counts[*]}" <<'PY'
import csv, sys
from math import comb

runs, costs, counts = sys.argv[1], sys.argv[2], sys.argv[3].split()
med = {}  # (study, cell, network, seed, kind, quantity) -> the run's median
for r in csv.DictReader(open(runs)):
    if r["variant"] != "T":
        continue
    med[(r["study"], r["cell"], r["network"], int(r["seed"]), r["target_kind"], r["quantity"])] = float(r["median"])
cost = {(s, c): float(w) for s, c, w in csv.reader(open(costs))}

def interval(d, confidence=0.95):
    """The sign-test interval of the median of d: [d_(k), d_(n+1-k)], the largest k with coverage."""
    d, n = sorted(d), len(d)
    best = None
    for k in range(1, n // 2 + 1):
        cover = 1 - 2 * sum(comb(n, i) for i in range(k)) / 2 ** n
        if cover >= confidence:
            best = (d[k - 1], d[n - k])
    return best

def median(v):
    v = sorted(v)
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])

def ratios(study, cell, base_study, base_cell, network, kind, q):
    out = []
    for (s, c, n, seed, k, qq), m in med.items():
        if (s, c, n, k, qq) != (study, cell, network, kind, q):
            continue
        b = med.get((base_study, base_cell, network, seed, kind, q))
        if b:
            out.append(100.0 * (m / b - 1.0))
    return out

def cell_text(values):
    if not values:
        return "–"
    iv = interval(values)
    text = "%+.1f" % median(values)
    return text + (" [%+.1f, %+.1f]" % iv if iv else " (too few seeds)")

quantities = [("self", "pose"), ("self", "twist"), ("teammate", "pose"), ("ball", "position"), ("ball", "velocity")]
parts = lambda loc, ball, walls: "estimators.localization=%s;estimators.ball=%s;estimators.ball_walls=%s" % (loc, ball, walls)
T = ("parts", parts("pose_twist_pf", "oosm_pf", "off"))
rows = [
    ("T", T),
    ("T + walls", ("parts", parts("pose_twist_pf", "oosm_pf", "on"))),
    ("T + U's ball filter (no walls)", ("parts", parts("pose_twist_pf", "oosm_kf_vision", "off"))),
    ("T + U's ball filter + walls", ("parts", parts("pose_twist_pf", "oosm_kf_vision", "on"))),
    ("T + EKF (no walls)", ("parts", parts("pose_twist_ekf", "oosm_pf", "off"))),
    ("TE (T + EKF + walls)", ("parts", parts("pose_twist_ekf", "oosm_pf", "on"))),
    ("T + EKF + U's ball filter (no walls)", ("parts", parts("pose_twist_ekf", "oosm_kf_vision", "off"))),
    ("U (T + EKF + U's ball filter + walls)", ("parts", parts("pose_twist_ekf", "oosm_kf_vision", "on"))),
]
rows += [("T, %s ball particles" % n, ("particles", "estimators.ball_pf.particles=%s" % n)) for n in counts[1:]]
print("| configuration | " + " | ".join("%s %s, %% vs T" % q for q in quantities) + " | wall s |")
print("|---|" + "---|" * len(quantities) + "--:|")
for label, (study, cell) in rows:
    # T's own particle count is the first of the particle series; compare the series with T too.
    cells = [cell_text(ratios(study, cell, T[0], T[1], "medium", k, q)) for k, q in quantities]
    print("| %s | %s | %.2f |" % (label, " | ".join(cells), cost.get((study, cell), float("nan"))))
print()
print("**Enough ball particles.** The smallest count whose doubling changes T's median ball position")
print("error by less than 2 % (the median of the per-seed ratios of the doubled count to it, medium network):")
print()
chosen = None
for a, b in zip(counts, counts[1:]):
    r = ratios("particles", "estimators.ball_pf.particles=%s" % b, "particles", "estimators.ball_pf.particles=%s" % a,
               "medium", "ball", "position")
    m = median(r) if r else float("nan")
    print("- %s to %s: %+.1f %%" % (a, b, m))
    if chosen is None and r and abs(m) < 2.0:
        chosen = a
print()
print("So %s." % ("%s particles" % chosen if chosen else "no count of the series (the largest is %s)" % counts[-1]))
PY
} | write_doc "$root/docs/ablation.md" "<!-- generated by scripts/ablation-study.sh below this line -->" \
  "U, part by part"
echo "wrote $root/docs/ablation.md and $root/docs/ablation/"
