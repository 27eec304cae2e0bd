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
