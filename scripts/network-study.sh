#!/usr/bin/env bash
# The network study of docs/network.md: (1) does `wmsim network fit` recover the simulator's own
# network? A 10-minute run of each thesis network with one chain per link, its messages.csv fitted
# on one link, the fit against the chain's parameters. (2) Does a trace carry a network's verdicts?
# U against T on the thesis world under the medium network three ways: the model itself, a
# recorded trace of it replayed (network.model trace), and the model fitted to that trace; the
# verdicts and medians side by side. (3) Does the two-state chain capture ns-3's WiFi? The fit of
# a 10-minute ns-3 recording of the thesis world with background load. (4) Where does U's lead
# over T hold under ns-3, with 3, 5 and 11 robots and background load from none to saturation?
# (5) What ns-3 costs.
# Usage: scripts/network-study.sh [SEEDS] [DURATION_S] [OUT_DIR] [NS3_SEEDS] [NS3_DURATION_S]
#        (defaults 20, 180, out/network, 20, 30)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seeds="${1:-20}"
duration="${2:-180}"
out="${3:-$root/out/network}"
ns3_seeds="${4:-20}"
ns3_duration="${5:-30}"
bash "$root/scripts/build.sh"
wmsim="${WMSIM_BUILD_DIR:-$root/build}/sim/wmsim"
figs="$root/docs/network"
mkdir -p "$out" "$figs"
source "$root/scripts/study-doc.sh"

# (1) Recovery. The recording seed 9001 is neither an evaluation nor a tuning seed.
for net in good medium bad; do
  "$wmsim" run --network "$net" --set network.links=per_link --seed 9001 --duration 600 --record full \
    --out "$out/record-$net" >/dev/null
  "$wmsim" network fit "$out/record-$net/messages.csv" --link 'alpha->beta' --out "$out/fit-$net" \
    > "$out/fit-$net.txt"
done
cp "$out/fit-medium/fit.png" "$figs/fit-medium.png"

# A value of a scenario block ("    latency_mean: 0.035 # ...") under SECTION (good, bad or "").
block_value() {
  awk -v sec="$2" -v key="$3" '
    /^  [a-z_]+:/ { cur = $1; sub(":", "", cur) }
    { k = $1; sub(":", "", k) }
    (sec == "" && $0 ~ "^  " key ":") || (sec != "" && cur == sec && $0 ~ "^    " key ":") { print $2; exit }' "$1"
}
bic_pick() { sed -n 's/.*BIC prefers \([0-9]\).*/\1/p' "$1"; }
ks_of() { sed -n 's/^fit against the trace: KS \([0-9.]*\);.*/\1/p' "$1"; }

# (2) Verdicts three ways: the medium model, its recorded trace replayed, the model fitted to it.
cat > "$out/trace.yaml" <<YAML
network:
  model: trace
  links: per_link
  trace:
    file: $out/record-medium/messages.csv
YAML
sed -n '/^network:/,$p' "$out/fit-medium/network.yaml" | sed 's/^  links: shared/  links: per_link/' > "$out/fitted.yaml"
start=$(date +%s)
"$wmsim" sweep --variants T,U --networks medium --seeds "$seeds" --duration "$duration" --record summary \
  --set network.links=per_link --out "$out/model" >/dev/null
"$wmsim" sweep "$out/trace.yaml" --variants T,U --networks medium --seeds "$seeds" --duration "$duration" \
  --record summary --out "$out/trace" >/dev/null
# --networks sets network.condition: custom keeps the fitted good_fraction.
"$wmsim" sweep "$out/fitted.yaml" --variants T,U --networks custom --seeds "$seeds" --duration "$duration" \
  --record summary --out "$out/fitted" >/dev/null
took=$(( $(date +%s) - start ))
for w in model trace fitted; do "$wmsim" report "$out/$w" --baseline T >/dev/null; done

# (3) ns-3's WiFi with four background stations of 100 broadcasts a second, recorded and fitted.
load="--set network.model=ns3 --set network.ns3.background.stations=4 --set network.ns3.background.rate=100"
"$wmsim" run $load --seed 9001 --duration 600 --record full --out "$out/record-ns3" >/dev/null
"$wmsim" network fit "$out/record-ns3/messages.csv" --link 'alpha->beta' --out "$out/fit-ns3" > "$out/fit-ns3.txt"
cp "$out/fit-ns3/fit.png" "$figs/fit-ns3.png"

# (4) Teams of 3 (the thesis world), 5 (the thesis field) and 11 (a 12 x 9 m field, its landmarks
# scaled from the thesis's) under ns-3, background load none, 4 and 8 stations of 100 broadcasts
# of 1000 bytes a second (the robots' broadcasts share 6.5 Mbit/s; 8 stations offer 6.4).
cp "$root/scenarios/thesis.yaml" "$out/team3.yaml"
{
  echo "robots:"
  echo "  team:"
  i=0
  for x in -3 0 3; do for y in -1.5 1.5; do
    i=$((i + 1)); [ $i -le 5 ] && echo "    - {name: r$i, start: [$x, $y, 0]}"
  done; done
} > "$out/team5.yaml"
{
  echo "field: {length: 12, width: 9}"
  echo "robots:"
  echo "  team:"
  i=0
  for x in -4.5 -1.5 1.5 4.5; do for y in -3 0 3; do
    i=$((i + 1)); [ $i -le 11 ] && echo "    - {name: r$i, start: [$x, $y, 0]}"
  done; done
  echo "ball: {start: [0.7, 0.7]}"
  echo "sensors:"
  echo "  vision:"
  echo "    landmarks: [[-6, -4.5], [-6, 4.5], [6, -4.5], [6, 4.5], [0, -4.5], [0, 4.5], [0, -1.5], [0, 1.5],"
  echo "                [-6, -3], [-6, 3], [-4.66667, -3], [-4.66667, 3], [6, -3], [6, 3], [4.66667, -3], [4.66667, 3]]"
} > "$out/team11.yaml"
start3=$(date +%s)
"$wmsim" sweep --scenarios "$out/team3.yaml,$out/team5.yaml,$out/team11.yaml" --variants T,U --networks good \
  --seeds "$ns3_seeds" --duration "$ns3_duration" --record summary --set network.model=ns3 \
  --grid network.ns3.background.stations=0,4,8 --set network.ns3.background.rate=100 --out "$out/ns3" >/dev/null
took3=$(( $(date +%s) - start3 ))
for team in team3 team5 team11; do
  for bg in 0 4 8; do
    "$wmsim" report "$out/ns3" --baseline T --where scenario=$team --where network.ns3.background.stations=$bg \
      >/dev/null
  done
done

# (4b) The thesis's ten variants on the thesis world under ns-3 at each load, judged by the thesis's
# findings (docs/results.md's rule). The WiFi is the sweep's one network, "good": the checks the
# findings make on the medium and bad networks have no runs.
"$wmsim" sweep "$out/team3.yaml" --networks good --seeds "$ns3_seeds" --duration "$ns3_duration" --record summary \
  --set network.model=ns3 --set network.ns3.background.rate=100 --grid network.ns3.background.stations=0,4,8 \
  --out "$out/ns3-thesis" >/dev/null
for bg in 0 4 8; do
  "$wmsim" report "$out/ns3-thesis" --where network.ns3.background.stations=$bg >/dev/null
done
finding_verdict() {  # REPORT N: the verdict cell of finding N's row
  grep -E "^\| $2 \| [A-Z]+ vs [A-Z]+ \|" "$1" | head -1 | awk -F'|' '{ gsub(/ /, "", $4); print $4 }'
}

# (5) One 60 s run of T per team and load, alone on one core.
cost_rows=""
for team in team3 team5 team11; do
  for bg in 0 4 8; do
    secs=$( { /usr/bin/time -f "%U" taskset -c 0 "$wmsim" run "$out/$team.yaml" --variant T --set network.model=ns3 \
      --set network.ns3.background.stations=$bg --set network.ns3.background.rate=100 --duration 60 \
      --record summary --threads 1 --out "$out/cost-$team-$bg" >/dev/null; } 2>&1 | tail -1)
    model=$( { /usr/bin/time -f "%U" taskset -c 0 "$wmsim" run "$out/$team.yaml" --variant T --duration 60 \
      --record summary --threads 1 --out "$out/cost-$team-chain" >/dev/null; } 2>&1 | tail -1)
    cost_rows+="| ${team#team} | $bg | $model | $secs | $(awk -v s="$secs" 'BEGIN { printf "%.0fx", 60 / s }') |"$'\n'
  done
done

# The rows of the report's table of U against T (its section "U: T vs U").
verdict_rows() {
  awk '/^### U: T vs U/ { on = 1; next } /^##/ { on = 0 } on' "$1/report.md" |
    grep -E '^\| (self|teammate|ball) (pose|twist|position|velocity): U lower than T \|' |
    awk -F'|' -v w="$2" '{ printf "| %s | %s | %s | %s | %s | %s | %s |\n", w, $2, $4, $5, $8, $9, $15 }' |
    sed 's/: U lower than T//; s/  */ /g'
}

{
  cat <<MD

## Does the fit recover the simulator's own network?

A 600 s run of the thesis world on each network with one chain per link
(\`--set network.links=per_link\`, seed 9001), its \`messages.csv\` fitted on the link alpha->beta
(20 000 messages, 30 ms apart):

    wmsim run --network medium --set network.links=per_link --seed 9001 --duration 600 --record full --out rec
    wmsim network fit rec/messages.csv --link 'alpha->beta'

| network | | good_fraction | mean_bad_dwell (s) | good latency min / mean / sd (s) | good loss | bad latency min / mean / sd (s) | bad loss | KS | BIC prefers |
|---|---|--:|--:|---|--:|---|--:|--:|--:|
MD
  for net in good medium bad; do
    case "$net" in good) f=0.8 ;; medium) f=0.5 ;; bad) f=0.2 ;; esac
    echo "| $net | the chain | $f | 1 | 0.02 / 0.035 / 0.01 | 0.05 | 0.15 / 0.3 / 0.1 | 0.65 | | |"
    b="$out/fit-$net/network.yaml"
    printf '| | fitted | %s | %s | %s / %s / %s | %s | %s / %s / %s | %s | %s | %s |\n' \
      "$(block_value "$b" "" good_fraction)" "$(block_value "$b" "" mean_bad_dwell)" \
      "$(block_value "$b" good latency_min)" "$(block_value "$b" good latency_mean)" \
      "$(block_value "$b" good latency_sd)" "$(block_value "$b" good loss)" \
      "$(block_value "$b" bad latency_min)" "$(block_value "$b" bad latency_mean)" \
      "$(block_value "$b" bad latency_sd)" "$(block_value "$b" bad loss)" \
      "$(ks_of "$out/fit-$net.txt")" "$(bic_pick "$out/fit-$net.txt")"
  done
  cat <<MD

The fitted values are estimates from one 10-minute sample of the chain, so they differ from the
chain's parameters by that sample's own variation (its 600 s hold about 120, 300 and 480 bad
dwells on the good, medium and bad networks); \`tests/comms/network_fit_test.cpp\`
holds the fit to the states each message was really sent in, within bounds set by their standard
errors. The goodness of fit of the medium network's fit (\`fit.png\` of its folder):

![network fit of the medium network's trace](network/fit-medium.png)

## Does a trace carry a network's verdicts?

U against T (\`wmsim report DIR --baseline T\`), ${seeds} seeds of ${duration} s of the thesis world,
under the medium network three ways, each with one chain (or one reading of the trace) per link:
**model**, the thesis's chain; **trace**, the 600 s recording above replayed on each link from
its own offset (\`network.model: trace\`); **fitted**, the chain fitted to that recording (its
\`network.yaml\`). If the trace replay and the fit are sound, the verdicts agree. The sweeps took ${took} s
of wall time on $(nproc) cores.

    bash scripts/network-study.sh ${seeds} ${duration}

| network | check | median T | median U | effect Δ (HL) | 95 % interval | verdict |
|---|---|--:|--:|--:|---|---|
MD
  for w in model trace fitted; do verdict_rows "$out/$w" "$w"; done
  cat <<MD

## Does the two-state chain capture ns-3's WiFi?

A 600 s ns-3 run of the thesis world (ad hoc 802.11n, four background stations of 100 broadcasts
of 1000 bytes a second), its \`messages.csv\` fitted on the link alpha->beta:

    wmsim run $load --seed 9001 --duration 600 --record full --out rec
    wmsim network fit rec/messages.csv --link 'alpha->beta'

\`\`\`
$(sed -n '1,/^fit against/p' "$out/fit-ns3.txt" | sed "s|$root/||")
\`\`\`

![network fit of an ns-3 trace](network/fit-ns3.png)

## Where does U's lead hold under ns-3?

U against T (\`wmsim report DIR --baseline T --where ...\`), ${ns3_seeds} seeds of ${ns3_duration} s, over
ns-3's WiFi (ad hoc) with teams of 3 (the thesis world), 5 (the thesis field) and 11 robots (a
12 x 9 m field, its 16 landmarks scaled from the thesis's), and 0, 4 or 8 background stations of
100 broadcasts of 1000 bytes a second (8 offer 6.4 Mbit/s to a 6.5 Mbit/s broadcast channel). The
sweep took ${took3} s of wall time on $(nproc) cores.

| robots | background | check | median T | median U | effect Δ (HL) | 95 % interval | verdict |
|---|---|---|--:|--:|--:|---|---|
MD
  for team in team3 team5 team11; do
    for bg in 0 4 8; do
      rep="$out/ns3/report-scenario=$team,network.ns3.background.stations=$bg.md"
      [ -f "$rep" ] || rep="$(ls "$out"/ns3/report-*"$team"*"stations=$bg"*.md | head -1)"
      awk '/^### U: T vs U/ { on = 1; next } /^##/ { on = 0 } on' "$rep" |
        grep -E '^\| (self|teammate|ball) (pose|twist|position|velocity): U lower than T \|' |
        awk -F'|' -v t="${team#team}" -v b="$bg" \
          '{ printf "| %s | %s | %s | %s | %s | %s | %s | %s |\n", t, b, $2, $4, $5, $8, $9, $15 }' |
        sed 's/: U lower than T//; s/  */ /g'
    done
  done
  cat <<MD

## Where do the thesis's findings hold under ns-3?

The thesis's ten variants, ${ns3_seeds} seeds of ${ns3_duration} s of the thesis world over ns-3's WiFi with 0, 4 or 8
background stations, each judged by the thesis's findings (\`wmsim report DIR --where
network.ns3.background.stations=B\`, the rule of docs/results.md). The WiFi is the sweep's one
network (named good): a finding's checks on the medium and bad networks have no runs here, so a
finding made on those too is judged on the good network's checks alone. Beside them, the verdicts
on the thesis's own three networks (docs/results.md, 20 seeds of 180 s).

| finding | comparison | thesis's networks | ns-3, 0 stations | ns-3, 4 stations | ns-3, 8 stations |
|--:|---|---|---|---|---|
MD
  for f in 1 2 3 4 5 6 7 8 9; do
    row="$(grep -E "^\| $f \| [A-Z]+ vs [A-Z]+ \|" "$root/docs/results.md" | head -1)"
    cmp="$(awk -F'|' '{ gsub(/^ +| +$/, "", $3); print $3 }' <<<"$row")"
    thesis="$(awk -F'|' '{ gsub(/ /, "", $4); print $4 }' <<<"$row")"
    printf '| %s | %s | %s |' "$f" "$cmp" "$thesis"
    for bg in 0 4 8; do
      printf ' %s |' "$(finding_verdict "$out/ns3-thesis/report-network.ns3.background.stations=$bg.md" "$f")"
    done
    echo
  done
  cat <<MD

## What ns-3 costs

One 60 s run of T per team and load at record level \`summary\`, \`--threads 1\`, pinned to one
core (user CPU seconds; the chain is the thesis's hidden-Markov model on the same team):

| robots | background stations | the chain, s | ns-3, s | ns-3, real-time factor |
|---|---|--:|--:|--:|
${cost_rows}
MD
} | write_doc "$root/docs/network.md" "<!-- Everything below is generated by scripts/network-study.sh. -->" \
  "The network"
echo "wrote $root/docs/network.md and $figs/"
