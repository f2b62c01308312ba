#!/usr/bin/env bash
# Quick start, command 2: the whole test suite.
#   1. Release build with g++ (-Werror): the libraries, the tool, the examples and the data
#      tests (real mocap files: fast optimised), ctest
#   2. AddressSanitizer + UndefinedBehaviorSanitizer build with clang (-Werror),
#      also instrumented for libFuzzer: the core tests, the examples, ctest
#   3. ThreadSanitizer build of the runtime and the crowd example (clang), run on 4 threads, and streamed
#   4. every libFuzzer target from the sanitizer build, WAVANIM_FUZZ_SECONDS each (default 6)
#   5. the browser viewer: its WebAssembly build (emscripten) and page, tested in Debian's Chromium
# Data tests use ../shared/data (or $WAVANIM_DATA) and skip without it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
jobs=$(nproc)
stage() { echo "== [$(date +%T), ${SECONDS}s] $*"; }

stage "Release build and tests (g++)"
bash scripts/configure.sh build/release -DCMAKE_BUILD_TYPE=Release -DWAVANIM_WERROR=ON -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" \
  -DWAVANIM_CORE_TESTS=OFF -DWAVANIM_DATA_TESTS=ON -DWAVANIM_PYTHON=ON
cmake --build build/release -j"$jobs"
stage "Release tests"
ctest --test-dir build/release --output-on-failure -j"$jobs"

stage "AddressSanitizer + UndefinedBehaviorSanitizer build and tests (clang)"
CC=clang CXX=clang++ bash scripts/configure.sh build/sanitize -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
  -DWAVANIM_SANITIZE=ON -DWAVANIM_FUZZERS=ON -DWAVANIM_BUILD_TESTS=ON -DWAVANIM_WERROR=ON \
  -DWAVANIM_CORE_TESTS=ON -DWAVANIM_DATA_TESTS=OFF
cmake --build build/sanitize -j"$jobs"
stage "Sanitizer tests"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/sanitize --output-on-failure -j"$jobs"

stage "ThreadSanitizer: the runtime under the crowd example (clang)"
CC=clang CXX=clang++ bash scripts/configure.sh build/tsan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
  -DWAVANIM_TSAN=ON -DWAVANIM_BUILD_TOOLS=OFF -DWAVANIM_BUILD_TESTS=OFF -DWAVANIM_WERROR=ON
cmake --build build/tsan -j"$jobs" --target wavanim-crowd
mkdir -p build/tsan/clips
build/release/examples/crowd/wavanim-crowd --write-clips build/tsan/clips --characters 1 --frames 1 --quiet >/dev/null
TSAN_OPTIONS=halt_on_error=1:abort_on_error=1 build/tsan/examples/crowd/wavanim-crowd \
  --clips build/tsan/clips/walk.wclip,build/tsan/clips/run.wclip --characters 64 --frames 30 --threads 4
# Streamed: the parts arrive in a shuffled order while the characters sample.
TSAN_OPTIONS=halt_on_error=1:abort_on_error=1 build/tsan/examples/crowd/wavanim-crowd \
  --clips build/tsan/clips/walk.wclip,build/tsan/clips/run.wclip --characters 64 --frames 60 --threads 3 --stream

stage "Fuzzers"
bash scripts/fuzz.sh "${WAVANIM_FUZZ_SECONDS:-6}" build/sanitize

stage "Browser viewer: WebAssembly build, page, Chromium tests (docs/viewer.md#tests)"
bash scripts/build_web.sh build/release
node web/tests/run.mjs --wavanim build/release/bake/wavanim --out build/release/web-test
stage "all test stages passed"
