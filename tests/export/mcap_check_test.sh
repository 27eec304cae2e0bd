#!/usr/bin/env bash
# The exported file read by the reference MCAP library (@mcap/core, tools/mcap-check): CRCs,
# schemas, every message against its schema, counts against the run's CSV files. A corrupted copy
# must be refused, so the check is seen to fail.
# Usage: mcap_check_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build="$1" src="$2" work="$3"
check="$src/tools/mcap-check"
if [ ! -d "$check/node_modules/@mcap/core" ]; then
  echo "tools/mcap-check/node_modules is missing: run scripts/build.sh (it runs npm ci there)" >&2
  exit 1
fi
rm -rf "$work"
mkdir -p "$work"
"$build/sim/wmsim" run --duration 5 --record particles --out "$work/run" >/dev/null
"$build/sim/wmsim" export "$work/run" --mcap "$work/run.mcap"
node "$check/check.mjs" "$work/run.mcap" "$work/run"

# One byte changed inside the first chunk's records: the chunk's CRC no longer holds.
cp "$work/run.mcap" "$work/bad.mcap"
printf '\x00' | dd of="$work/bad.mcap" bs=1 seek=4096 conv=notrunc 2>/dev/null
if node "$check/check.mjs" "$work/bad.mcap" "$work/run" >"$work/bad.log" 2>&1; then
  echo "a corrupted file passed the check" >&2
  exit 1
fi
grep -q "CRC" "$work/bad.log" || { echo "the corrupted file failed, but not on a CRC:" >&2; cat "$work/bad.log" >&2; exit 1; }
# A row more in the run's messages.csv than messages on /messages.
tail -n 1 "$work/run/messages.csv" >>"$work/run/messages.csv"
if node "$check/check.mjs" "$work/run.mcap" "$work/run" >"$work/count.log" 2>&1; then
  echo "a count that does not match passed the check" >&2
  exit 1
fi
grep -q "/messages: " "$work/count.log" || { cat "$work/count.log" >&2; exit 1; }

# Three against three: the opponents in /scene and /tf, each observer's opponent tracks on
# /estimates/OBSERVER/opponents, checked report by report against estimates.csv.
"$build/sim/wmsim" run "$src/scenarios/match.yaml" --duration 3 --record particles --out "$work/match" >/dev/null
"$build/sim/wmsim" export "$work/match" --mcap "$work/match.mcap"
node "$check/check.mjs" "$work/match.mcap" "$work/match" | tee "$work/match.log"
grep -q "opponent-track reports against estimates.csv" "$work/match.log" || { echo "no opponent tracks were checked" >&2; exit 1; }
# One opponent-track row less in estimates.csv than the file's tracks.
row=$(grep -n -m 1 ',opponent:' "$work/match/estimates.csv" | cut -d: -f1)
sed -i "${row}d" "$work/match/estimates.csv"
if node "$check/check.mjs" "$work/match.mcap" "$work/match" >"$work/tracks.log" 2>&1; then
  echo "a missing opponent track passed the check" >&2
  exit 1
fi
grep -q "/opponents: .* tracks at" "$work/tracks.log" || { cat "$work/tracks.log" >&2; exit 1; }
rm -rf "$work"
echo "mcap check: passed"
