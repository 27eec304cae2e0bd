# Sourced by the study scripts (realism-study.sh, latency-study.sh).

# write_doc DOC MARKER TITLE: writes DOC as what stood above MARKER in it (the hand-written
# discussion, kept across regenerations; "# TITLE" the first time), the MARKER line, and then
# standard input (the generated part).
write_doc() {
  local doc="$1" marker="$2" title="$3" kept="" body
  if [ -f "$doc" ] && grep -qF "$marker" "$doc"; then
    kept="$(sed "/$(printf '%s' "$marker" | sed 's/[^^]/[&]/g; s/\^/\\^/g')/,\$d" "$doc")"
  fi
  body="$(mktemp)"
  cat > "$body"
  {
    if [ -n "$kept" ]; then printf '%s\n\n' "$kept"; else printf '# %s\n\n' "$title"; fi
    echo "$marker"
    cat "$body"
  } > "$doc"
  rm -f "$body"
}

# quantity_unit QUANTITY: the unit of a summary.csv quantity's errors, as quantity_unit in
# eval/samples.cpp says (tests/docs_test.py checks that the two agree).
quantity_unit() {
  case "$1" in
    velocity) echo "m/s" ;;
    pose) echo "m-equiv." ;;
    twist) echo "m/s-equiv." ;;
    cardinality_error) echo "targets" ;;
    *) echo "m" ;;
  esac
}

# world_table SUMMARY STAT KIND QUANTITY "VARIANTS" "WORLDS" [STRIP]: a markdown table of the STAT
# (median or mean) of KIND QUANTITY errors in a sweep's pooled SUMMARY with a scenario axis: a
# row per world (named less the prefix STRIP), a column per variant and network.
world_table() {
  local summary="$1" stat="$2" kind="$3" q="$4" strip="${7:-}" v n w
  local -a vs ws
  read -r -a vs <<< "$5"
  read -r -a ws <<< "$6"
  printf '| world |'; for v in "${vs[@]}"; do for n in good medium bad; do printf ' %s %s |' "$v" "$n"; done; done; echo
  printf '|---|'; for v in "${vs[@]}"; do for n in good medium bad; do printf -- '--:|'; done; done; echo
  for w in "${ws[@]}"; do
    printf '| %s |' "${w#"$strip"}"
    for v in "${vs[@]}"; do
      for n in good medium bad; do
        awk -F, -v v="$v" -v n="$n" -v w="$w" -v k="$kind" -v q="$q" -v stat="$stat" \
          'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
           $c["variant"] == v && $c["network"] == n && $c["scenario"] == w && $c["target_kind"] == k &&
           $c["quantity"] == q { printf " %.3f |", $c[stat] }' "$summary"
      done
    done
    echo
  done
}

# per_run_csv SWEEP_DIR: every finished run's summary.csv rows as one CSV on standard output, with
# the run's cell (the grid values of its folder, "k1=v1;k2=v2", "" without axes) and seed: the per-seed numbers
# behind a study's tables and verdicts, sorted so that the file is the same for the same runs.
per_run_csv() {
  local sweep="$1" f rel cell name seed
  echo "cell,variant,network,seed,target_kind,quantity,n,median,mean"
  find "$sweep/runs" -name summary.csv | while read -r f; do
    rel="${f#"$sweep/runs/"}"
    rel="${rel%/summary.csv}"
    name="${rel##*/}"
    cell=""
    [[ "$rel" == */* ]] && cell="${rel%/*}"
    cell="${cell//,/;}"  # a cell of several axes, "k1=v1;k2=v2": one CSV field
    seed="${name##*-}"
    awk -F, -v c="$cell" -v s="$seed" 'NR > 1 { print c "," $1 "," $2 "," s "," $3 "," $4 "," $5 "," $8 "," $11 }' "$f"
  done | LC_ALL=C sort -t, -k1,1 -k2,2 -k3,3 -k4,4n -k5,5 -k6,6
}

# study_slurm: sets the array `slurm` to --slurm and the words of WMSIM_SLURM_OPTIONS (extra sbatch
# options, e.g. "--slurm-option=--partition=short") when WMSIM_SLURM=1, else to nothing.
study_slurm() {
  slurm=()
  if [[ "${WMSIM_SLURM:-0}" == 1 ]]; then
    slurm=(--slurm)
    # shellcheck disable=SC2206
    slurm+=(${WMSIM_SLURM_OPTIONS:-})
  fi
}

# wait_for_collect WMSIM STUDY DIR...: waits until the collect job of each sweep DIR submitted to
# Slurm has written summary.csv (`wmsim sweep DIR --status` says when, read whole before grep looks
# at it). A collect job that fails (a task failed or was cancelled) writes none: after
# WMSIM_SLURM_WAIT seconds (default 6 h) it prints the status, names the sweep and returns 1.
wait_for_collect() {
  local wmsim="$1" study="$2" d status deadline
  shift 2
  deadline=$(( $(date +%s) + ${WMSIM_SLURM_WAIT:-21600} ))
  for d in "$@"; do
    until status="$("$wmsim" sweep "$d" --status)" && grep -q '^  summary.csv: written' <<<"$status"; do
      if (( $(date +%s) > deadline )); then
        echo "$status"
        echo "$study: $d has no summary.csv yet; see $d/slurm/*.log, then run this script again" >&2
        return 1
      fi
      sleep 20
    done
  done
}

# kept_wall_seconds OUT TOOK SWEPT: the wall time, in s, of the sweeps that made every run of a
# study. When each "N runs (...)" line of SWEPT (the sweeps' standard output) says "(0 done
# before", TOOK (the seconds they took now) is kept as OUT/wall-seconds; prints what is kept there
# (nothing when the runs were resumed before any was kept).
kept_wall_seconds() {
  local out="$1" took="$2" swept="$3"
  if grep -q " runs (" <<<"$swept" && ! grep " runs (" <<<"$swept" | grep -qv "(0 done before"; then
    echo "$took" > "$out/wall-seconds"
  fi
  cat "$out/wall-seconds" 2>/dev/null || true
}
