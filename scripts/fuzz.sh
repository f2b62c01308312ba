#!/usr/bin/env bash
# Runs each libFuzzer target for SECONDS (default 60).
#   bash scripts/fuzz.sh 600               # builds build/fuzz (clang, ASan + UBSan) first
#   bash scripts/fuzz.sh 10 build/sanitize # uses an existing build configured with -DWAVANIM_FUZZERS=ON
# Corpora live in BUILD/corpus/<target>, seeded from tests/fuzz/seeds and from
# files the demo and train-prior generate; crashes go to BUILD/crashes.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
build=${2:-}
targets=(fuzz_bvh fuzz_asf_amc fuzz_gltf fuzz_acl_sjson fuzz_prior_asset fuzz_wclip)
if [ -z "$build" ]; then
  build=build/fuzz
  CC=clang CXX=clang++ bash scripts/configure.sh "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DWAVANIM_FUZZERS=ON \
    -DWAVANIM_BUILD_TESTS=OFF -DWAVANIM_WERROR=ON >/dev/null
fi
cmake --build "$build" -j"$(nproc)" --target "${targets[@]}" wavanim
tool=$build/bake/wavanim
mkdir -p "$build"/crashes "$build"/demo
"$tool" demo --export-only --frames 8 --output-dir "$build"/demo >/dev/null
"$tool" demo --export-only --frames 240 --output-dir "$build"/demo240 >/dev/null
"$tool" train-prior "$build"/demo240/walk.bvh -o "$build"/demo/walk.wprior \
  --components 2 --factors 1 --iterations 3 --quiet 2>/dev/null
"$tool" demo --export-only --frames 40 --output-dir "$build"/demo40 >/dev/null
"$tool" bake "$build"/demo40/walk.bvh -o "$build"/demo/walk.wclip --max-error 0.1 --foot-ik --quiet
"$tool" bake "$build"/demo40/walk.bvh -o "$build"/demo/walk-packed.wclip --max-error 0.1 --coding packed --quiet
# One target: corpus seeded, run for $seconds, its summary in $build/fuzz-$t.log.
run_target() {
  local t=$1 corpus=$build/corpus/$1
  mkdir -p "$corpus"
  cp -n tests/fuzz/seeds/"${t#fuzz_}"/* "$corpus"/ 2>/dev/null || true
  case $t in
    fuzz_bvh) cp -n "$build"/demo/walk.bvh "$corpus"/ ;;
    fuzz_gltf) cp -n "$build"/demo/walk.glb "$corpus"/ ;;
    fuzz_prior_asset) cp -n "$build"/demo/walk.wprior "$corpus"/ ;;
    fuzz_wclip) cp -n "$build"/demo/walk.wclip "$build"/demo/walk-packed.wclip "$corpus"/ ;;
  esac
  { echo "-- $t for ${seconds}s"
    ASAN_OPTIONS=detect_leaks=1 "$build"/tests/fuzz/"$t" -max_total_time="$seconds" -max_len=65536 -timeout=10 \
      -rss_limit_mb=2048 -artifact_prefix="$build"/crashes/"$t"- -print_final_stats=1 "$corpus" 2>&1 |
      grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb)|ERROR|SUMMARY|Done" || true
  } >"$build"/fuzz-"$t".log
}
# As many targets at once as there are cores (each fuzzer is single-threaded).
parallel=$(nproc)
for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$parallel" ]; do wait -n || true; done
  run_target "$t" &
done
wait
status=0
for t in "${targets[@]}"; do
  cat "$build"/fuzz-"$t".log
  if ls "$build"/crashes/"$t"-* >/dev/null 2>&1; then
    echo "$t: crash found ($build/crashes)"; status=1
  fi
done
exit $status
