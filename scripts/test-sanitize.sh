#!/usr/bin/env bash
# Builds with AddressSanitizer + UndefinedBehaviorSanitizer into build-asan/ and runs the whole
# test suite there. Any sanitizer report fails the test that triggered it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"
build="$root/build-asan"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWMSIM_SANITIZE=ON -DWMSIM_WERROR=ON -DWMSIM_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export LSAN_OPTIONS="suppressions=$root/tests/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The Slurm test sends the same program through a real scheduler; the shard and collect code it
# runs is under the sanitizers in sim/Study.* already.
log="$build/ctest-output.txt"
if ! ctest --test-dir "$build" --output-on-failure -j"$(nproc)" -LE slurm 2>&1 | tee "$log"; then
  # LeakSanitizer's own tracer (the thread that stops the others to scan their memory at exit) now
  # and then crashes while Mesa's llvmpipe threads wind down ("Tracer caught signal 11",
  # "LeakSanitizer has encountered a fatal error"): no report about the program, which passed.
  # Then, and only when the run holds no report (a leak, an AddressSanitizer or UBSan error), the
  # failed tests run once more; a real failure fails again.
  if grep -q "LeakSanitizer has encountered a fatal error" "$log" &&
    ! grep -qE "ERROR: AddressSanitizer|ERROR: LeakSanitizer: detected|runtime error:" "$log"; then
    echo "test-sanitize: LeakSanitizer's tracer failed at a test's exit; running the failed tests once more"
    ctest --test-dir "$build" --output-on-failure --rerun-failed
  else
    exit 1
  fi
fi
