#!/usr/bin/env bash
# The resident form against the coefficient planes on ACL's six long CMU
# clips at ACL's own error and on CMU 01_01 at 0.01 cm (docs/benchmarks.md#runtime):
# per clip the bytes (the file as it ships, what the engine holds, the
# context per character) and the time of one sample (forward playback at
# 60 Hz, random, clip flushed), each form measured in the same run.
#   bash scripts/resident_timing.sh [DATA] [OUT]
# Needs build/bench (bash scripts/bench.sh builds it, or scripts/configure.sh
# build/bench -DWAVANIM_BENCHMARKS=ON and build the wavanim and
# wavanim-sample-timing targets).
set -euo pipefail
cd "$(dirname "$0")/.."
data=${1:-../shared/data}
out=${2:-build/resident-timing}
tool=build/bench/bake/wavanim
timing=build/bench/tests/bench/wavanim-sample-timing
mkdir -p "$out"
echo "| clip | ACL bytes | resident file = memory | planes in memory (range file) | context resident / planes | forward | random | clip flushed |"
echo "|---|---|---|---|---|---|---|---|"
for row in 104_30:0.0225:24377 13_07:0.0120:17917 27_06:0.0399:45181 49_09:0.0122:24809 49_15:0.0118:12122 81_18:0.0495:18863 01_01:0.01:-; do
  IFS=: read -r clip err acl <<< "$row"
  if [ "$clip" = 01_01 ]; then src="$data/cmu/mb2010/01_01.bvh"; else src="$data/acl-cmu/$clip.acl.sjson"; fi
  # Timing needs the skeleton section; the bytes are counted without it (the engine binds by hash).
  "$tool" bake "$src" -o "$out/$clip-resident.wclip" --max-error "$err" --quiet
  "$tool" bake "$src" -o "$out/$clip-range.wclip" --max-error "$err" --coding range --quiet
  "$tool" bake "$src" -o "$out/$clip-resident-s.wclip" --max-error "$err" --strip-skeleton --quiet --report "$out/$clip-resident.json"
  "$tool" bake "$src" -o "$out/$clip-range-s.wclip" --max-error "$err" --strip-skeleton --coding range --quiet --report "$out/$clip-range.json"
  r=$("$timing" "$out/$clip-resident.wclip")
  p=$("$timing" "$out/$clip-range.wclip" --planes)
  python3 - "$clip" "$acl" "$out/$clip-resident.json" "$out/$clip-range.json" "$r" "$p" <<'PY'
import json, re, sys
clip, acl, rj, pj, r, p = sys.argv[1:]
res, rng = json.load(open(rj)), json.load(open(pj))
num = lambda s, k: float(re.search(k + r" (\d+)", s).group(1))
ctx = lambda s: int(re.search(r"context (\d+) bytes", s).group(1))
mem = lambda s: int(re.search(r"(\d+) bytes in memory", s).group(1))
skeleton = mem(r) - res['compressed_bytes']  # the timed files embed the skeleton section; the counted ones do not
print(f"| {clip} | {acl} | {res['compressed_bytes']:,} | {mem(p) - skeleton:,} ({rng['compressed_bytes']:,}) | {ctx(r):,} / {ctx(p):,} | "
      f"{num(r,'forward')/1000:.2f} / {num(p,'forward')/1000:.2f} µs | {num(r,'random')/1000:.2f} / {num(p,'random')/1000:.2f} µs | "
      f"{num(r,'median[)]')/1000:.2f} / {num(p,'median[)]')/1000:.2f} µs |")
PY
done
