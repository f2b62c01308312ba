#!/usr/bin/env bash
# Builds the libFuzzer targets with clang and runs each for SECONDS (default 60).
#   bash scripts/fuzz.sh 600     # a longer session
# Corpora live in build/fuzz/corpus/<target>, seeded from tests/fuzz/seeds and
# from the demo's generated files; crashes are written to build/fuzz/crashes.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
targets=(fuzz_bvh fuzz_asf_amc fuzz_gltf fuzz_acl_sjson fuzz_prior_asset)
CC=clang CXX=clang++ cmake -S . -B build/fuzz -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DWAVANIM_FUZZERS=ON \
  -DWAVANIM_BUILD_TESTS=OFF -DWAVANIM_WERROR=ON >/dev/null
cmake --build build/fuzz -j"$(nproc)" --target "${targets[@]}"
# Seeds from the tool of the Release build (built first when missing).
tool=build/release/bake/wavanim
if [ ! -x "$tool" ]; then
  cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build/release -j"$(nproc)" --target wavanim
fi
mkdir -p build/fuzz/crashes build/fuzz/demo
"$tool" demo --frames 8 --output-dir build/fuzz/demo >/dev/null
"$tool" demo --frames 240 --output-dir build/fuzz/demo240 >/dev/null
"$tool" train-prior build/fuzz/demo240/walk.bvh -o build/fuzz/demo/walk.wprior \
  --components 2 --factors 1 --iterations 3 --quiet 2>/dev/null
for t in "${targets[@]}"; do
  corpus=build/fuzz/corpus/$t
  mkdir -p "$corpus"
  cp -n tests/fuzz/seeds/"${t#fuzz_}"/* "$corpus"/ 2>/dev/null || true
  case $t in
    fuzz_bvh) cp -n build/fuzz/demo/walk.bvh "$corpus"/ ;;
    fuzz_gltf) cp -n build/fuzz/demo/walk.glb "$corpus"/ ;;
    fuzz_prior_asset) cp -n build/fuzz/demo/walk.wprior "$corpus"/ ;;
  esac
  echo "-- $t for ${seconds}s"
  ASAN_OPTIONS=detect_leaks=1 build/fuzz/tests/fuzz/"$t" -max_total_time="$seconds" -max_len=65536 -timeout=10 \
    -rss_limit_mb=2048 -artifact_prefix=build/fuzz/crashes/"$t"- -print_final_stats=1 "$corpus" 2>&1 |
    grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb)|ERROR|SUMMARY|Done" || true
  if ls build/fuzz/crashes/"$t"-* >/dev/null 2>&1; then
    echo "$t: crash found (build/fuzz/crashes)"; exit 1
  fi
done
