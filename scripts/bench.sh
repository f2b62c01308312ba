#!/usr/bin/env bash
# Builds and runs the microbenchmarks (Release, -DWAVANIM_BENCHMARKS=ON).
# Extra arguments go to Google Benchmark, e.g. --benchmark_filter=Wavelet.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build/bench -DCMAKE_BUILD_TYPE=Release -DWAVANIM_BENCHMARKS=ON -DWAVANIM_BUILD_TESTS=OFF >/dev/null
cmake --build build/bench -j"$(nproc)" --target wavanim-bench
build/bench/tests/bench/wavanim-bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true "$@"
