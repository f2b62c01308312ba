#!/usr/bin/env bash
# Runs every libFuzzer target, for a time or for a number of executions.
#   bash scripts/fuzz.sh 600                    # each target 600 s; builds build/fuzz (clang, ASan + UBSan) first
#   bash scripts/fuzz.sh 10 build/sanitize      # uses an existing build configured with -DWAVANIM_FUZZERS=ON
#   bash scripts/fuzz.sh --runs 10000000        # the campaign of docs/reliability.md: 10^7 executions each
# Corpora live in BUILD/corpus/<target>, seeded from tests/fuzz/seeds and from
# files the demo and train-prior generate; dictionaries from tests/fuzz/dict;
# crashes go to BUILD/crashes; BUILD/fuzz-summary.tsv gets one line per target
# (executions, seconds, coverage edges, features, corpus files and bytes, findings).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=time
if [ "${1:-}" = "--runs" ]; then mode=runs; shift; fi
amount=${1:-60}
build=${2:-}
# Slowest first, so that the parallel runs end together.
targets=(fuzz_wclip fuzz_export_bvh fuzz_export_gltf fuzz_gltf fuzz_assimp fuzz_hierarchy fuzz_wpcs fuzz_asf_amc fuzz_acl_sjson fuzz_bvh fuzz_prior_asset
         fuzz_wsynth fuzz_sensor_csv fuzz_ply fuzz_pcd fuzz_events_json)
# WAVANIM_FUZZ_TARGETS="fuzz_bvh fuzz_gltf" runs only those.
if [ -n "${WAVANIM_FUZZ_TARGETS:-}" ]; then read -r -a targets <<<"$WAVANIM_FUZZ_TARGETS"; fi
if [ -z "$build" ]; then
  build=build/fuzz
  CC=clang CXX=clang++ bash scripts/configure.sh "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O2 -g1" -DWAVANIM_FUZZERS=ON \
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
"$tool" bake "$build"/demo40/walk.bvh -o "$build"/demo/walk-range.wclip --max-error 0.1 --coding range --quiet
"$tool" bake "$build"/demo40/walk.bvh -o "$build"/demo/walk-root-motion.wclip --max-error 0.1 --root-motion planar --foot-markers --quiet
# Synthesis seeds: one forearm accelerometer (a model small enough for the input size), its CSV and layout.
printf '{"sensors": [{"name": "arm", "joint": "LeftForeArm", "offset": [0.1, 0, 0]}]}\n' >"$build"/demo/arm.json
"$tool" simulate-sensors "$build"/demo40/walk.bvh -o "$build"/demo/arm.csv --layout "$build"/demo/arm.json 2>/dev/null
for m in linear knn lle; do
  "$tool" train-synth "$build"/demo240/walk.bvh -o "$build"/demo/arm-$m.wsynth --layout "$build"/demo/arm.json --method $m \
    --clusters 2 --k 2 --dimensions 2 --database 60
done
# Capture seeds: a few tiny synthetic frames (PLY) and their stream.
"$tool" synth-cloud "$build"/demo240/walk.bvh -o "$build"/demo/cloud --points 120 --cameras 4 --frames 3 --fps 30 2>/dev/null
"$tool" compress-cloud "$build"/demo/cloud --motion "$build"/demo/cloud/truth.bvh -o "$build"/demo/cloud.wpcs --motion-error 1 2>/dev/null
# One target: corpus seeded, run, its summary in $build/fuzz-$t.log and a line of $build/fuzz-summary-$t.tsv.
run_target() {
  local t=$1 corpus=$build/corpus/$1 seeds=${1#fuzz_} dict=""
  case $t in fuzz_export_*) seeds=export ;; esac
  mkdir -p "$corpus"
  cp -n tests/fuzz/seeds/"$seeds"/* "$corpus"/ 2>/dev/null || true
  case $t in
    fuzz_bvh) cp -n "$build"/demo/walk.bvh "$corpus"/ ;;
    fuzz_gltf) cp -n "$build"/demo/walk.glb "$corpus"/ ;;
    fuzz_prior_asset) cp -n "$build"/demo/walk.wprior "$corpus"/ ;;
    fuzz_wclip) cp -n "$build"/demo/walk.wclip "$build"/demo/walk-packed.wclip "$build"/demo/walk-range.wclip "$build"/demo/walk-root-motion.wclip "$corpus"/ ;;
    fuzz_wsynth) cp -n "$build"/demo/arm-*.wsynth "$corpus"/ ;;
    fuzz_sensor_csv) head -c 1000 "$build"/demo/arm.csv >"$corpus"/arm.csv; cp -n "$build"/demo/arm.json "$corpus"/ ;;
    fuzz_ply) cp -n "$build"/demo/cloud/frame_00000.ply "$corpus"/ ;;
    fuzz_wpcs) cp -n "$build"/demo/cloud.wpcs "$corpus"/ ;;
  esac
  [ -f tests/fuzz/dict/"$seeds".dict ] && dict=-dict=tests/fuzz/dict/"$seeds".dict
  local limit=-max_total_time="$amount"
  # --runs: N executions, or $WAVANIM_FUZZ_MAX_SECONDS (default 3600) if that comes first.
  [ "$mode" = runs ] && limit="-runs=$amount -max_total_time=${WAVANIM_FUZZ_MAX_SECONDS:-3600}"
  # Inputs up to 1 KiB: twice the executions per second of 16 KiB at the same
  # coverage; depth beyond that is the hierarchy generator's part. It builds
  # thousands of joints an input (a few executions a second), so in --runs
  # mode it runs for a time instead ($WAVANIM_FUZZ_HIERARCHY_SECONDS, 900).
  local max_len=1024
  [ "$t" = fuzz_wclip ] && max_len=16384  # an asset is larger than 1 KiB: truncated, none would load
  [ "$t" = fuzz_wsynth ] && max_len=131072  # the seed models are 10-70 KB
  [ "$t" = fuzz_prior_asset ] && max_len=131072  # the seed prior is 76 KB (its Gaussian baseline is 96 x 96 doubles)
  [ "$t" = fuzz_wpcs ] && max_len=65536     # the seed stream is ~10 KB
  [ "$t" = fuzz_ply ] && max_len=4096       # the seed frame: 30 points
  [ "$t" = fuzz_assimp ] && max_len=4096    # the seed Collada chain is ~2.5 KB
  if [ "$t" = fuzz_hierarchy ]; then
    max_len=128
    [ "$mode" = runs ] && limit=-max_total_time="${WAVANIM_FUZZ_HIERARCHY_SECONDS:-900}"
  fi
  # The hierarchy generator builds up to 4096 joints deep: on a 512 KiB stack a
  # recursive walk over them overflows, where 8 MiB would hide it.
  local stack=8192
  [ "$t" = fuzz_hierarchy ] && stack=512
  local start=$SECONDS
  ( ulimit -s "$stack"
    ASAN_OPTIONS=detect_leaks=1 "$build"/tests/fuzz/"$t" $limit -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 $dict \
      -artifact_prefix="$build"/crashes/"$t"- -print_final_stats=1 "$corpus" >"$build"/fuzz-"$t".full.log 2>&1 ) || true
  grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb)|ERROR|SUMMARY|DONE|Done" "$build"/fuzz-"$t".full.log >"$build"/fuzz-"$t".log || true
  local execs cov ft findings
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$build"/fuzz-"$t".full.log | tail -1 || true)
  cov=$({ grep -oE 'cov: [0-9]+' "$build"/fuzz-"$t".full.log || true; } | tail -1 | cut -d' ' -f2)
  ft=$({ grep -oE 'ft: [0-9]+' "$build"/fuzz-"$t".full.log || true; } | tail -1 | cut -d' ' -f2)
  findings=$(find "$build"/crashes -name "$t-*" | wc -l)
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$t" "${execs:-0}" $((SECONDS - start)) "${cov:-0}" "${ft:-0}" \
    "$(ls "$corpus" | wc -l)" "$(du -sb "$corpus" | cut -f1)" "$findings" >"$build"/fuzz-summary-"$t".tsv
}
# As many targets at once as there are cores (each fuzzer is single-threaded).
parallel=$(nproc)
for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$parallel" ]; do wait -n || true; done
  run_target "$t" &
done
wait
status=0
printf 'target\texecutions\tseconds\tcoverage_edges\tfeatures\tcorpus_files\tcorpus_bytes\tfindings\n' >"$build"/fuzz-summary.tsv
for t in "${targets[@]}"; do
  cat "$build"/fuzz-"$t".log
  cat "$build"/fuzz-summary-"$t".tsv >>"$build"/fuzz-summary.tsv
  if ls "$build"/crashes/"$t"-* >/dev/null 2>&1; then
    echo "$t: crash found ($build/crashes)"; status=1
  fi
done
column -t -s $'\t' "$build"/fuzz-summary.tsv
exit $status
