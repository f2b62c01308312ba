#!/usr/bin/env bash
# Builds and runs the microbenchmarks (Release, -DWAVANIM_BENCHMARKS=ON).
# Extra arguments go to Google Benchmark, e.g. --benchmark_filter=Wavelet.
# WAVANIM_BENCH_MARCH=x86-64-v3 builds for that instruction set (here: AVX2 +
# FMA) in build/bench-x86-64-v3, as an engine compiling for it would; the
# default is the compiler's baseline (x86-64: SSE2).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh --bench
march=${WAVANIM_BENCH_MARCH:-}
dir=build/bench${march:+-$march}
bash scripts/configure.sh "$dir" -DCMAKE_BUILD_TYPE=Release -DWAVANIM_BENCHMARKS=ON -DWAVANIM_BUILD_TESTS=OFF \
  -DCMAKE_CXX_FLAGS="${march:+-march=$march -Wno-array-bounds}" >/dev/null
cmake --build "$dir" -j"$(nproc)" --target wavanim-bench
"$dir"/tests/bench/wavanim-bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true "$@"
