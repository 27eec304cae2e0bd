#!/usr/bin/env bash
# Builds wmsim without its heavy parts (no Python, no OSMesa renderer, no MCAP export, no ns-3) into
# build-minimal/ and checks that the run, a sweep and a report work there, and that the commands
# needing a missing part say so and exit 1. The dependencies come from scripts/install-deps.sh.
# Usage: scripts/build-minimal.sh
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-minimal"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DWMSIM_WERROR=ON -DWMSIM_PYTHON=OFF -DWMSIM_RENDER=OFF \
  -DWMSIM_MCAP=OFF -DWMSIM_NS3=OFF -DBUILD_TESTING=OFF -DWMSIM_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target wmsim
wmsim="$build/sim/wmsim"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$wmsim" run --duration 2 --record errors --out "$work/run" >/dev/null
"$wmsim" sweep --variants O,T --networks good --seeds 1 --duration 2 --out "$work/sweep" >/dev/null 2>&1
"$wmsim" report "$work/sweep" >/dev/null
# The missing parts: exit 1, naming the option that builds them.
expect_refusal() {
  local what="$1"
  shift
  set +e
  message="$("$@" 2>&1 >/dev/null)"
  status=$?
  set -e
  if [ "$status" -ne 1 ] || ! grep -q "$what" <<<"$message"; then
    echo "build-minimal: '$*' gave exit $status: $message" >&2
    exit 1
  fi
}
expect_refusal "WMSIM_RENDER=OFF" "$wmsim" render "$work/run" --out "$work/run.mp4"
expect_refusal "WMSIM_MCAP=OFF" "$wmsim" export "$work/run" --mcap "$work/run.mcap"
expect_refusal "WMSIM_PYTHON=OFF" "$wmsim" run --plugin "$root/examples/python/landmark_ekf.py" --variant PyEKF \
  --duration 1 --out "$work/py"
expect_refusal "WMSIM_NS3=OFF" "$wmsim" run --set network.model=ns3 --duration 1 --out "$work/ns3"
if [ -e "$work/ns3" ]; then echo "build-minimal: the refused ns-3 run left $work/ns3" >&2; exit 1; fi
if ldd "$wmsim" | grep -Eiq 'libpython|libzstd|libOSMesa|libns3'; then
  echo "build-minimal: $wmsim links a heavy part:" >&2
  ldd "$wmsim" | grep -Ei 'libpython|libzstd|libOSMesa|libns3' >&2
  exit 1
fi
echo "build-minimal: wmsim without Python, the renderer, MCAP and ns-3 runs, sweeps and reports, and says what it lacks"
