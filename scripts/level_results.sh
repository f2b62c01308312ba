#!/usr/bin/env bash
# The level-count table of docs/compression.md#levels: compact bytes of each
# clip set baked at 0, 1, 2 and 3 levels and with the default level race,
# summed, with how far the race is from the best level count of each clip.
#   bash scripts/level_results.sh [DATA] [OUT]
# Needs build/release (bash scripts/setup.sh), or WAVANIM_TOOL.
set -euo pipefail
cd "$(dirname "$0")/.."
data=${1:-../shared/data}
out=${2:-build/level-results}
tool=${WAVANIM_TOOL:-build/release/bake/wavanim}
mkdir -p "$out"
acl="104_30:0.0225 13_07:0.0120 27_06:0.0399 49_09:0.0122 49_15:0.0118 81_18:0.0495"
short="09_02:0.0107 127_14:0.0109 102_09:0.0118 140_05:0.0094 103_01:0.0111 93_01:0.0111 76_07:0.0086 81_16:0.0002 82_01:0.0002 82_18:0.0002 121_10:0.00003"
cmu="cmu-amc/01/01_01.amc cmu-amc/01/01_11.amc cmu-amc/02/02_07.amc cmu-amc/03/03_02.amc cmu-amc/05/05_13.amc cmu-amc/49/49_20.amc cmu/daz/02/02_01.bvh cmu/daz/07/07_05.bvh cmu/mb2010/01_01.bvh"
gltf="gltf/CesiumMan/CesiumMan.glb gltf/Fox/Fox.glb"

# row LABEL TARGET_ARGS_FN CLIPS...: one table row; each clip "path[:max-error]".
row() {
  local label=$1 default_error=$2; shift 2
  local sums=(0 0 0 0 0) loss=0 best_total=0 wins=""
  for entry in "$@"; do
    local path=${entry%%:*} err=$default_error
    [[ $entry == *:* ]] && err=${entry##*:}
    local name; name=$(basename "${path%%.*}")
    local sizes=()
    for levels in 0 1 2 3 race; do
      "$tool" bake "$data/$path" -o "$out/$name-$levels.wclip" --max-error "$err" --strip-skeleton --levels "$levels" --coding range --quiet
      sizes+=("$(stat -c %s "$out/$name-$levels.wclip")")
    done
    local best=${sizes[0]} best_l=0
    for l in 1 2 3; do (( sizes[l] < best )) && best=${sizes[l]} best_l=$l; done
    for i in 0 1 2 3 4; do sums[i]=$((sums[i] + sizes[i])); done
    best_total=$((best_total + best)); wins="$wins $best_l"
  done
  local counts="" count w
  for l in 0 1 2 3; do
    count=0
    for w in $wins; do (( w == l )) && count=$((count + 1)); done
    counts="$counts$count/"
  done
  printf "| %s | %s | %s | %s | %s | **%s** | %s | %s (%+.1f %%) |\n" "$label" "${sums[0]}" "${sums[1]}" "${sums[2]}" "${sums[3]}" "${sums[4]}" \
    "${counts%/}" "$best_total" "$(echo "100 * (${sums[4]} - $best_total) / $best_total" | bc -l)"
}

echo "| clips, target | L = 0 | L = 1 | L = 2 | L = 3 | race (default) | clips best at L = 0/1/2/3 | best per clip (race against it) |"
echo "|---|---|---|---|---|---|---|---|"
row "six long ACL clips (24 Hz), ACL's error" 0 $(for c in $acl; do echo "acl-cmu/${c%%:*}.acl.sjson:${c##*:}"; done)
row "eleven short ACL clips (1–31 frames), ACL's error" 0 $(for c in $short; do echo "acl-cmu/${c%%:*}.acl.sjson:${c##*:}"; done)
row "nine CMU clips (120 Hz), \`--max-error 0.01\`" 0.01 $cmu
row "the same nine, \`--max-error 0.1\`" 0.1 $cmu
row "two glTF samples, \`--max-error 0.01\`" 0.01 $gltf
