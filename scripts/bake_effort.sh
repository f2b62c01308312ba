#!/usr/bin/env bash
# Bake time against bytes (docs/compression.md#bake-time): the six long ACL
# clips at ACL's own error and CMU 01_01 at 0.01 cm, resident, with the
# default search, --effort fast and --selection standard; one core each.
#   bash scripts/bake_effort.sh [DATA] [OUT]
set -euo pipefail
cd "$(dirname "$0")/.."
data=${1:-../shared/data}
out=${2:-build/bake-effort}
tool=${WAVANIM_TOOL:-build/release/bake/wavanim}
mkdir -p "$out"
echo "| clip | frames | default: bytes, ms | --effort fast | --selection standard |"
echo "|---|---|---|---|---|"
for row in 104_30:0.0225 13_07:0.0120 27_06:0.0399 49_09:0.0122 49_15:0.0118 81_18:0.0495 01_01:0.01; do
  IFS=: read -r clip err <<< "$row"
  if [ "$clip" = 01_01 ]; then src="$data/cmu/mb2010/01_01.bvh"; else src="$data/acl-cmu/$clip.acl.sjson"; fi
  "$tool" bake "$src" -o "$out/$clip.wclip" --max-error "$err" --strip-skeleton --quiet --report "$out/$clip.json"
  "$tool" bake "$src" -o "$out/$clip-fast.wclip" --max-error "$err" --strip-skeleton --effort fast --quiet --report "$out/$clip-fast.json"
  "$tool" bake "$src" -o "$out/$clip-standard.wclip" --max-error "$err" --strip-skeleton --selection standard --quiet --report "$out/$clip-standard.json"
  python3 - "$clip" "$out" <<'PY'
import json, sys
clip, out = sys.argv[1:]
r = [json.load(open(f"{out}/{clip}{s}.json")) for s in ("", "-fast", "-standard")]
cell = lambda j: f"{j['compressed_bytes']:,}, {j['bake_ms']:.0f} ms" + ("" if j["target_met"] else " (target missed)")
print(f"| {clip} | {r[0]['frames']} | " + " | ".join(cell(j) for j in r) + " |")
PY
done
