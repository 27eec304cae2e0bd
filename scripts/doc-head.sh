# Sourced by the study scripts: doc_head DOC MARKER TITLE prints what stands above MARKER in DOC
# (the hand-written discussion, kept across regenerations), or "# TITLE" when DOC has no marker
# yet, then the marker line; the script prints the generated part after it.
doc_head() {
  local doc="$1" marker="$2" title="$3" kept=""
  if [ -f "$doc" ] && grep -qF "$marker" "$doc"; then
    kept="$(sed "/$(printf '%s' "$marker" | sed 's/[^^]/[&]/g; s/\^/\\^/g')/,\$d" "$doc")"
  fi
  if [ -n "$kept" ]; then printf '%s\n\n' "$kept"; else printf '# %s\n\n' "$title"; fi
  echo "$marker"
}
