#!/usr/bin/env bash
# A sharded sweep through a real Slurm: the single-node cluster of scripts/slurm-local.sh (started
# here if it is not up, and stopped again afterwards). Checks that
#  1. `wmsim sweep ... --slurm` ends with every array task and the collect job COMPLETED, and its
#     summary.csv is byte-identical to a local sweep of the same grid;
#  2. an array task cancelled with scancel leaves the grid incomplete (the collect job says which
#     runs are missing and fails), and submitting the same command again completes it without
#     redoing the runs that had finished.
# Where Slurm cannot start, the test fails and says why.
# Usage: slurm_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build="$1" src="$2" work="$3"
wmsim="$build/sim/wmsim"
slurm_local="$src/scripts/slurm-local.sh"
rm -rf "$work"
mkdir -p "$work"

fail() { echo "FAIL: $*" >&2; exit 1; }

started=0
if ! bash "$slurm_local" status >/dev/null 2>&1; then
  bash "$slurm_local" start || fail "Slurm did not start here (scripts/slurm-local.sh start failed; see its message above)"
  started=1
fi
cleanup() { if [ "$started" = 1 ]; then bash "$slurm_local" stop >/dev/null 2>&1 || true; fi; }
trap cleanup EXIT
export SLURM_CONF="${WMSIM_SLURM_DIR:-/tmp/wmsim-slurm}/slurm.conf"

# Waits until every job (array tasks included) of the given ids has ended; prints "ID STATE" lines.
wait_jobs() {
  local ids="$1" deadline=$(( $(date +%s) + 300 )) states
  while :; do
    states="$(squeue --states=all -h -j "$ids" -o '%i %T' 2>/dev/null || true)"
    if [ -n "$states" ] && ! grep -Eq ' (PENDING|RUNNING|CONFIGURING|COMPLETING|REQUEUED|RESIZING|SUSPENDED)$' <<<"$states"; then
      echo "$states"
      return 0
    fi
    [ "$(date +%s)" -lt "$deadline" ] || fail "jobs $ids did not end within 300 s: $states"
    sleep 0.5
  done
}
# The array and collect job ids of DIR's latest submission.
job_ids() { tail -n 1 "$1/slurm/jobs"; }

grid=(--variants S,T --networks good,bad --seeds 2 --duration 5 --grid network.bad.latency_mean=0.3,0.6 --jobs 1)

echo "== a local sweep and the same grid through Slurm"
"$wmsim" sweep "${grid[@]}" --out "$work/local" >/dev/null 2>&1
"$wmsim" sweep "${grid[@]}" --out "$work/slurm" --slurm --slurm-tasks 3
read -r array collect < <(job_ids "$work/slurm")
states="$(wait_jobs "$array,$collect")"
echo "$states"
[ "$(grep -c ' COMPLETED$' <<<"$states")" -eq 4 ] || fail "expected 3 array tasks and the collect job COMPLETED, got: $states"
cmp "$work/local/summary.csv" "$work/slurm/summary.csv" || fail "the Slurm sweep's summary.csv differs from the local one"
"$wmsim" sweep "$work/slurm" --status | grep -q "16 of 16 runs finished" || fail "--status does not see the finished grid"

echo "== a task cancelled midway, then the same command submitted again"
long=(--variants S,T --networks good,bad --seeds 6 --duration 40 --jobs 1)
"$wmsim" sweep "${long[@]}" --out "$work/local-long" >/dev/null 2>&1
"$wmsim" sweep "${long[@]}" --out "$work/cancel" --slurm --slurm-tasks 2
read -r array collect < <(job_ids "$work/cancel")
# Cancel task 1 once its shard has finished a run or two (its runs are the odd positions of the grid).
deadline=$(( $(date +%s) + 120 ))
until [ "$(find "$work/cancel/runs" -name summary.csv 2>/dev/null | wc -l)" -ge 3 ]; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "no run finished within 120 s"
  sleep 0.1
done
scancel "${array}_1"
states="$(wait_jobs "$array,$collect")"
echo "$states"
grep -q "^${array}_1 CANCELLED" <<<"$states" || fail "task 1 was not cancelled: $states"
grep -q "^$collect FAILED" <<<"$states" || fail "the collect job should fail on the incomplete grid: $states"
grep -q "runs are not finished" "$work/cancel/slurm/collect.log" || fail "collect.log does not say which runs are missing"
[ ! -e "$work/cancel/summary.csv" ] || fail "an incomplete grid has a summary.csv"
before="$(find "$work/cancel/runs" -name summary.csv -printf '%p %i %T@\n' | sort)"
finished_before="$(wc -l <<<"$before")"
[ "$finished_before" -lt 24 ] || fail "the cancelled task had finished its whole shard; nothing left to test"

"$wmsim" sweep "${long[@]}" --out "$work/cancel" --slurm --slurm-tasks 2
read -r array2 collect2 < <(job_ids "$work/cancel")
[ "$array2" != "$array" ] || fail "no new submission"
states="$(wait_jobs "$array2,$collect2")"
echo "$states"
[ "$(grep -c ' COMPLETED$' <<<"$states")" -eq 3 ] || fail "the resubmission did not complete: $states"
cmp "$work/local-long/summary.csv" "$work/cancel/summary.csv" || fail "the completed grid's summary.csv differs from the local sweep's"
after="$(find "$work/cancel/runs" -name summary.csv -printf '%p %i %T@\n' | sort)"
# Every run finished before the resubmission is still the same file, untouched.
missing="$(comm -23 <(echo "$before") <(echo "$after"))"
[ -z "$missing" ] || fail "finished runs were redone: $missing"
grep -h "done before" "$work/cancel/slurm/"shard-*.log
echo "ok: $finished_before of 24 runs had finished before the resubmission and were kept"
