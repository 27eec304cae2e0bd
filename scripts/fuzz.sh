#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang and runs each for a bounded time (default 60 s).
# Seeds: the shipped scenarios and the malformed corpus. A crash leaves its input in
# build-fuzz/crashes/ and fails the script; fix it and add the input to the corpus.
# Usage: scripts/fuzz.sh [seconds_per_harness]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
bash "$root/scripts/install-deps.sh"
build="$root/build-fuzz"
CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWMSIM_FUZZ=ON -DWMSIM_NS3=OFF \
  -DBUILD_TESTING=OFF -DWMSIM_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target fuzz_scenario fuzz_csv fuzz_sketch fuzz_trace
mkdir -p "$build/crashes" "$build/corpus/scenario" "$build/corpus/csv" "$build/corpus/sketch" "$build/corpus/trace"
cp "$root"/scenarios/*.yaml "$root"/tests/scenarios/malformed/*.yaml "$build/corpus/scenario/"
printf 't,object,x\n0.000000,ball,1.000000\n' > "$build/corpus/csv/seed.csv"
printf 'send_time,latency,link\n0.01,0.03,a->b\n0.02,lost,b->a\n' > "$build/corpus/trace/timed.csv"
printf '25.1\n\nlost\n31\n' > "$build/corpus/trace/plain.txt"
# errors.sketch seeds without their 8-byte checksum, which the harness appends.
for f in "$root"/tests/eval/sketches/*.sketch; do head -c -8 "$f" > "$build/corpus/sketch/$(basename "$f")"; done
for h in scenario csv sketch trace; do
  echo "fuzz_$h: ${seconds} s"
  "$build/fuzz/fuzz_$h" "$build/corpus/$h" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$build/crashes/$h-" -print_final_stats=1 2>"$build/fuzz_$h.log" \
    || { tail -40 "$build/fuzz_$h.log"; echo "fuzz_$h found a problem; input in $build/crashes/"; exit 1; }
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$build/fuzz_$h.log" | sed "s/^/  /"
done
