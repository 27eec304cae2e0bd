#!/usr/bin/env bash
# Cost against team size (docs/performance.md, "Team size"): bench/team_bench runs variants T, U
# and UK at 1 and 2 threads (run --threads) on teams of 3, 5, 7 and 11 a side, with and without
# as many opponents, and 64 robots alone, each run 30 s of seed 1 at record level summary, and
# writes docs/performance_team.csv; gnuplot draws docs/performance_team.png from it. Meant for a
# quiet machine with at least two cores: the 1-thread runs use one core, the 2-thread runs two.
# Usage: scripts/team-size.sh [SECONDS] [VARIANTS] [THREADS]   (defaults: 30, T,U,UK, 1,2)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-30}"
variants="${2:-T,U,UK}"
threads="${3:-1,2}"
bash "$root/scripts/build.sh"
bench="${WMSIM_BUILD_DIR:-$root/build}/bench/team_bench"
csv="$root/docs/performance_team.csv"
"$bench" "$seconds" "$variants" "$threads" "$csv.partial"
mv "$csv.partial" "$csv"
(cd "$root" && gnuplot docs/performance_team.gp)
echo "wrote $csv and docs/performance_team.png"
