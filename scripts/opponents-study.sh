#!/usr/bin/env bash
# The opponents study on scenarios/match.yaml (three against three): how much the teammates'
# shared sightings improve each robot's opponent tracks (GOSPA) on each network, and how the
# tracker's settings were chosen. Three sweeps and the write-up docs/opponents.md:
#   out/opponents/sharing: variants O and T x networks good, medium, bad x
#     estimators.opponent_tracker.use_teammates = true, false x SEEDS seeds;
#   out/opponents/late: T x the three networks x estimators.opponent_tracker.late = retrodict,
#     as_current (late sightings with and without out-of-sequence handling) x SEEDS seeds;
#   out/opponents/tuning: T on the good and bad networks, one tracker setting at a time (--vary).
# Usage: scripts/opponents-study.sh [SEEDS] [DURATION_S] [OUT_DIR]   (defaults 20, 180, out/opponents)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seeds="${1:-20}"
duration="${2:-180}"
out="${3:-$root/out/opponents}"
bash "$root/scripts/build.sh"
wmsim="${WMSIM_BUILD_DIR:-$root/build}/sim/wmsim"
match="$root/scenarios/match.yaml"
key=estimators.opponent_tracker

start=$(date +%s)
"$wmsim" sweep "$match" --variants O,T --networks good,medium,bad --seeds "$seeds" --duration "$duration" \
  --grid "$key.use_teammates=true,false" --record samples --out "$out/sharing"
sharing_s=$(( $(date +%s) - start ))
start=$(date +%s)
"$wmsim" sweep "$match" --variants T --networks good,medium,bad --seeds "$seeds" --duration "$duration" \
  --grid "$key.late=retrodict,as_current" --record samples --out "$out/late"
late_s=$(( $(date +%s) - start ))
tuning_seeds=$(( seeds < 4 ? seeds : 4 ))
start=$(date +%s)
"$wmsim" sweep "$match" --variants T --networks good,bad --seeds "$tuning_seeds" --duration "$duration" --record samples \
  --vary "$key.confirm_hits=1,2,3" --vary "$key.confirm_looks=2,3,5" --vary "$key.delete_misses=3,6,12" \
  --vary "$key.max_coast=0.5,1.5,3" --vary "$key.process_noise=0.5,2,8" --vary "$key.miss_sigma=0.15,0.3,0.6" \
  --out "$out/tuning"
tuning_s=$(( $(date +%s) - start ))

# Each robot's GOSPA against its teammates' sharing, side by side: compare draws the opponents'
# figure beside the usual one.
figs="$root/docs/opponents"
mkdir -p "$figs"
for net in good medium bad; do
  png=$("$wmsim" compare "$out/sharing" T T --network "$net" --where "$key.use_teammates=false" \
        --against-where "$key.use_teammates=true" | sed -n 's/^wmsim compare: //p' | grep -- '-opponents.png$')
  cp "$png" "$figs/compare-T-own-shared-$net-opponents.png"
done

doc="$root/docs/opponents.md"
source "$root/scripts/study-doc.sh"
# The per-run numbers behind the tables, for a reader to check them.
mkdir -p "$root/docs/opponents"
{
  echo "study,$(per_run_csv "$out/sharing" | head -1)"
  for s in sharing late tuning; do per_run_csv "$out/$s" | tail -n +2 | sed "s/^/$s,/"; done
} > "$root/docs/opponents/per-run.csv"
python3 - "$out" "$seeds" "$duration" "$tuning_seeds" "$sharing_s" "$tuning_s" "$(nproc)" "$late_s" <<'PY' |
import csv, math, os, sys
out, seeds, duration, tuning_seeds, sharing_s, tuning_s, cores, late_s = sys.argv[1:]
key = "estimators.opponent_tracker.use_teammates"
nets = ["good", "medium", "bad"]
parts = ["gospa", "gospa_localization", "gospa_missed", "gospa_false", "cardinality_error", "ospa", "assigned_error"]

def pooled(path):
    rows = {}
    for r in csv.DictReader(open(path)):
        if r["target_kind"] == "opponents":
            rows[(r["variant"], r["network"], r.get(key, ""), r["quantity"])] = r
    return rows

sharing = pooled(os.path.join(out, "sharing", "summary.csv"))
# Per-seed means of GOSPA, for the paired comparison: each run's own summary.csv.
def run_mean(variant, net, share, seed):
    path = os.path.join(out, "sharing", "runs", f"{key}={share}", f"{variant}-{net}-{seed}", "summary.csv")
    for r in csv.DictReader(open(path)):
        if r["target_kind"] == "opponents" and r["quantity"] == "gospa":
            return float(r["mean"])
    raise SystemExit(path + ": no GOSPA row")

print(f"""
## The study

Three sweeps of `scenarios/match.yaml` (the thesis world with three opponents roaming under the
robots' planner), {duration} s runs, every robot's tracks scored against the true opponents every
30 ms by GOSPA (c = 1 m, p = 2, alpha = 2). Means and medians are pooled over seeds, robots and
periods from the runs' samples (record level samples: exact).

    bash scripts/opponents-study.sh {seeds} {duration}

- `out/opponents/sharing`: variants O and T x networks good, medium, bad x
  `estimators.opponent_tracker.use_teammates` = true (the default: each tracker takes its own
  sightings and the teammates' broadcast ones) or false (its own only) x {seeds} seeds:
  {sharing_s} s of wall time on {cores} cores.
- `out/opponents/late`: T x the three networks x `estimators.opponent_tracker.late` = retrodict (the
  default) or as_current x {seeds} seeds: {late_s} s.
- `out/opponents/tuning`: T on the good and bad networks, one tracker setting at a time around the
  defaults (`--vary`), {tuning_seeds} seeds: {tuning_s} s.

## Shared sightings against the own only

GOSPA and its parts (means, m; per sample the squares of the parts add up to GOSPA's square, the means
of the parts do not), the error per assigned opponent (the localization part grows with the number of
opponents tracked; this is its root-mean-square per assigned pair, so trackers that track different
numbers compare), the cardinality
error (mean | tracks - opponents |) and OSPA, pooled; "gain" is the relative drop of the mean GOSPA
from own to shared; "seeds better" counts the seeds whose mean GOSPA is lower with sharing, with the
median of the per-seed differences (own - shared).
""")
for variant in ["T", "O"]:
    print(f"### {variant}\n")
    print("| network | sightings | GOSPA median | GOSPA mean | localization | per assigned | missed | false | cardinality error | OSPA mean | gain | seeds better | median paired Δ |")
    print("|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|")
    for net in nets:
        means = {}
        for share, label in [("false", "own"), ("true", "shared")]:
            q = {p: sharing[(variant, net, share, p)] for p in parts}
            means[share] = float(q["gospa"]["mean"])
            row = f"| {net} | {label} | {float(q['gospa']['median']):.3f} | {float(q['gospa']['mean']):.3f} | "
            cols = ["gospa_localization", "assigned_error", "gospa_missed", "gospa_false", "cardinality_error"]
            row += " | ".join(f"{float(q[p]['mean']):.3f}" for p in cols) + f" | {float(q['ospa']['mean']):.3f} |"
            if share == "true":
                diffs = sorted(run_mean(variant, net, "false", s) - run_mean(variant, net, "true", s) for s in range(1, int(seeds) + 1))
                better = sum(d > 0 for d in diffs)
                mid = len(diffs) // 2
                med = diffs[mid] if len(diffs) % 2 else 0.5 * (diffs[mid - 1] + diffs[mid])
                gain = 100.0 * (means["false"] - means["true"]) / means["false"]
                row += f" {gain:.1f} % | {better} of {len(diffs)} | {med:.4f} |"
            else:
                row += " | | |"
            print(row)
    print()
print("![T, own sightings only (A) against shared (B), on the bad network](opponents/compare-T-own-shared-bad-opponents.png)\n")

late_key = "estimators.opponent_tracker.late"
late = {}
for r in csv.DictReader(open(os.path.join(out, "late", "summary.csv"))):
    if r["target_kind"] == "opponents":
        late[(r["network"], r[late_key], r["quantity"])] = float(r["mean"])
print("""## Late sightings: retrodicted or taken as current

T with sharing; a teammate's sighting older than the track it updates is retrodicted (Bar-Shalom's
one-step update at its time, the default) or taken as if made at the newest own look's time (no
out-of-sequence handling). Means (m); "gain" is the drop of the mean GOSPA from as_current to
retrodict.
""")
print("| network | late | GOSPA | localization | per assigned | missed | false | OSPA | gain |")
print("|---|---|--:|--:|--:|--:|--:|--:|--:|")
for net in nets:
    for mode in ["as_current", "retrodict"]:
        q = lambda p: late[(net, mode, p)]
        before = late[(net, "as_current", "gospa")]
        gain = 100.0 * (before - q("gospa")) / before if mode == "retrodict" else None
        print(f"| {net} | {mode} | {q('gospa'):.3f} | {q('gospa_localization'):.3f} | {q('assigned_error'):.3f} | {q('gospa_missed'):.3f} | "
              f"{q('gospa_false'):.3f} | {q('ospa'):.3f} | " + ("" if gain is None else f"{gain:.1f} %") + " |")
print()

tuning = list(csv.DictReader(open(os.path.join(out, "tuning", "summary.csv"))))
keys = [k for k in tuning[0] if k.startswith("estimators.")]
# In a one-at-a-time design each key keeps its baseline in every cell but its own: the most
# common value of each column is the baseline.
from collections import Counter
base = {k: Counter(r[k] for r in tuning).most_common(1)[0][0] for k in keys}
cells = {}
for r in tuning:
    if r["target_kind"] != "opponents":
        continue
    moved = [f"{k.split('.')[-1]} = {r[k]}" for k in keys if r[k] != base[k]]
    cells.setdefault(moved[0] if moved else "defaults", {})[(r["network"], r["quantity"])] = float(r["mean"])
print("""## How the tracker's settings were chosen

T, one setting moved at a time from the defaults (model/estimator_params.hpp,
`OpponentTrackerParams`), mean GOSPA and its parts (m) on the good and the bad network:
""")
print("| setting | good GOSPA | localization | missed | false | bad GOSPA | localization | missed | false |")
print("|---|--:|--:|--:|--:|--:|--:|--:|--:|")
order = ["defaults"] + sorted(c for c in cells if c != "defaults")
for c in order:
    q = cells[c]
    vals = [q[(n, p)] for n in ["good", "bad"] for p in ["gospa", "gospa_localization", "gospa_missed", "gospa_false"]]
    print(f"| {c} | " + " | ".join(f"{v:.4f}" for v in vals) + " |")
print()
PY
  write_doc "$doc" "<!-- Everything below is generated by scripts/opponents-study.sh. -->" \
  "Opponents: how much do shared sightings help?"
echo "wrote $doc and $figs/"
