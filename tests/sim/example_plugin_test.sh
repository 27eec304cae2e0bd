#!/usr/bin/env bash
# The C++ example plugin as a user builds it: wmsim installed with `cmake --install`, the example
# copied out and built with find_package(wmsim), then swept beside O and T and reported.
# Usage: example_plugin_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build="$1" source="$2" work="$3"
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cp -r "$source/examples/cpp-plugin" "$work/plugin"
cmake -S "$work/plugin" -B "$work/plugin/build" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/plugin/build" >/dev/null
so="$work/plugin/build/libball_ekf.so"
wmsim="$work/prefix/bin/wmsim"
"$wmsim" variants --plugin "$so" | grep -q '^EKF .*plugin'
"$wmsim" sweep --plugin "$so" --variants O,T,EKF --networks good --seeds 2 --duration 20 --jobs 2 --out "$work/sweep" 2>/dev/null
"$wmsim" report "$work/sweep" >/dev/null
test -s "$work/sweep/report.md"
"$wmsim" compare "$work/sweep" T EKF >/dev/null
test -s "$work/sweep/figures/compare-T-EKF-all.png"
# The EKF's ball error is scored like a built-in's, and is far below the naive O's.
median() { awk -F, -v v="$1" '$1 == v && $3 == "ball" && $4 == "position" { print $8 }' "$work/sweep/summary.csv"; }
o=$(median O) ekf=$(median EKF)
echo "ball position median: O $o m, EKF $ekf m"
awk -v o="$o" -v e="$ekf" 'BEGIN { exit !(e > 0 && e < o) }'
