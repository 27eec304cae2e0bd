#!/usr/bin/env bash
# The C++ example plugin as a user builds it: wmsim installed with `cmake --install`, the example
# copied out and built with find_package(wmsim), then its ball tracker swept beside O and T (as the
# variant line EKF and as estimators.ball of U) and reported.
# Usage: example_plugin_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build="$1" source="$2" work="$3"
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
# The package is the public headers and nothing of wmsim's internals.
headers=$(cd "$work/prefix/include" && find . -type f | sort | tr '\n' ' ')
test "$headers" = "./wmsim/components.hpp ./wmsim/types.hpp ./wmsim/world_model.hpp " || {
  echo "installed headers: $headers"
  exit 1
}
# Of shared objects only the Python module and ns-3's module (network.model ns3), which the
# installed program loads from PREFIX/lib/wmsim (checked below), not from the build tree.
ns3_module="$work/prefix/lib/wmsim/libwmsim_ns3.so"
test -z "$(find "$work/prefix" -name '*.a' -o -name '*.so*' | grep -v -e dist-packages -e "^$ns3_module\$" || true)"
cp -r "$source/examples/cpp-plugin" "$work/plugin"
cmake -S "$work/plugin" -B "$work/plugin/build" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/plugin/build" >/dev/null
so="$work/plugin/build/libball_ekf.so"
wmsim="$work/prefix/bin/wmsim"
if [ -e "$ns3_module" ]; then
  LD_DEBUG=files "$wmsim" run --set network.model=ns3 --duration 1 --record summary --out "$work/ns3" \
    2>"$work/ns3.log" >/dev/null
  grep -qF "file=$ns3_module [" "$work/ns3.log"
fi
"$wmsim" variants --plugin "$so" | grep -q "^EKF  *pose_twist_pf  *ekf_ball .*(plugin $so)"
"$wmsim" components --plugin "$so" | grep -q "^ball *ekf_ball .*(plugin $so)"
"$wmsim" sweep --plugin "$so" --variants O,T,EKF --networks good --seeds 2 --duration 20 --jobs 2 --out "$work/sweep" 2>/dev/null
"$wmsim" report "$work/sweep" >/dev/null
test -s "$work/sweep/report.md"
"$wmsim" compare "$work/sweep" T EKF >/dev/null
test -s "$work/sweep/figures/compare-T-EKF-all.png"
# The run records the plugin's ball tracker and the variant line in its provenance.
grep -q "role: ball_tracker" "$work/sweep/runs/EKF-good-1/provenance.yaml"
grep -q "role: variant" "$work/sweep/runs/EKF-good-1/provenance.yaml"
# The EKF's ball error is scored like a built-in's, and is far below the naive O's.
median() { awk -F, -v v="$1" '$1 == v && $3 == "ball" && $4 == "position" { print $8 }' "$work/sweep/summary.csv"; }
o=$(median O) ekf=$(median EKF)
echo "ball position median: O $o m, EKF $ekf m"
awk -v o="$o" -v e="$ekf" 'BEGIN { exit !(e > 0 && e < o) }'
# The component alone, in a built-in variant, with its own parameter.
"$wmsim" run --plugin "$so" --variant U --set estimators.ball=ekf_ball --set plugins.ekf_ball.process_noise=0.5 \
  --duration 5 --out "$work/u" >/dev/null
grep -q "process_noise: 0.5" "$work/u/scenario.yaml"
if "$wmsim" run --plugin "$so" --set plugins.ekf_ball.process_noise=-1 --duration 1 --out "$work/bad" 2>"$work/err"; then
  exit 1
fi
grep -q "plugins.ekf_ball.process_noise: -1 is refused by plugin $so: process_noise must be from 0 to 100" "$work/err"
test ! -e "$work/bad"
