#!/usr/bin/env bash
# Reproduces the tables of docs/compression.md from ../shared/data (or DATA):
#   bash scripts/compression_results.sh [DATA] [OUT]
# Needs build/release (bash scripts/setup.sh). Prints markdown tables; the
# assets and JSON reports go to OUT (default build/compression-results).
set -euo pipefail
cd "$(dirname "$0")/.."
data=${1:-../shared/data}
out=${2:-build/compression-results}
tool=${WAVANIM_TOOL:-build/release/bake/wavanim}  # or another build of the tool
mkdir -p "$out"/acl "$out"/amc "$out"/amc-skeleton "$out"/amc-auto "$out"/amc-smallest "$out"/foot

echo "### ACL clips at ACL's own max virtual-vertex error"
echo
echo "| clip | frames | ACL bytes | ACL vv (cm) | wavanim resident (file = memory) | × ACL | range-coded file | × ACL | in memory from it | wavanim vv (cm) | bake ms resident / range |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
total=0; acl_total=0; mem_total=0; resident_total=0
for row in 104_30:0.0225:24377 13_07:0.0120:17917 27_06:0.0399:45181 49_09:0.0122:24809 49_15:0.0118:12122 81_18:0.0495:18863; do
  IFS=: read -r clip err acl <<< "$row"
  "$tool" bake "$data/acl-cmu/$clip.acl.sjson" -o "$out/acl/$clip-resident.wclip" --max-error "$err" --strip-skeleton --coding resident --quiet --report "$out/acl/$clip-resident.json"
  "$tool" bake "$data/acl-cmu/$clip.acl.sjson" -o "$out/acl/$clip.wclip" --max-error "$err" --strip-skeleton --coding range --quiet --report "$out/acl/$clip.json"
  read -r frames bytes mem ms < <(python3 -c "import json;j=json.load(open('$out/acl/$clip.json'));print(j['frames'],j['compressed_bytes'],j['runtime_bytes'],round(j['bake_ms']))")
  read -r resident vv rms < <(python3 -c "import json;j=json.load(open('$out/acl/$clip-resident.json'));print(j['compressed_bytes'],j['max_vv_error_cm'],round(j['bake_ms']))")
  total=$((total + bytes)); acl_total=$((acl_total + acl)); mem_total=$((mem_total + mem)); resident_total=$((resident_total + resident))
  printf "| %s | %s | %s | %s | %s | %.3f | %s | %.3f | %s | %.4f | %s / %s |\n" "$clip" "$frames" "$acl" "$err" "$resident" "$(echo "$resident / $acl" | bc -l)" \
    "$bytes" "$(echo "$bytes / $acl" | bc -l)" "$mem" "$vv" "$rms" "$ms"
done
printf "| **six long clips** | 1942 | %s | ≤ 0.0495 | **%s** | **%.3f** | %s | %.3f | %s | | |\n\n" "$acl_total" "$resident_total" \
  "$(echo "$resident_total / $acl_total" | bc -l)" "$total" "$(echo "$total / $acl_total" | bc -l)" "$mem_total"
# The eleven short clips (ACL's errors from the BRIEF table; "≤ 0.0002" is
# taken as 0.0002), for the total over all 17.
short_total=0; short_acl=0
for row in 09_02:0.0107:3523 127_14:0.0109:3957 102_09:0.0118:2085 140_05:0.0094:1833 103_01:0.0111:1736 93_01:0.0111:1736 \
           76_07:0.0086:1654 81_16:0.0002:1401 82_01:0.0002:1401 82_18:0.0002:1401 121_10:0.00003:1147; do
  IFS=: read -r clip err acl <<< "$row"
  "$tool" bake "$data/acl-cmu/$clip.acl.sjson" -o "$out/acl/$clip.wclip" --max-error "$err" --strip-skeleton --coding range --quiet --report "$out/acl/$clip.json"
  short_total=$((short_total + $(python3 -c "import json;j=json.load(open('$out/acl/$clip.json'));assert j['max_vv_error_cm'] <= $err;print(j['compressed_bytes'])")))
  short_acl=$((short_acl + acl))
done
printf "The eleven short clips (1–31 frames): %s bytes against ACL's %s (%.3f×); all 17 clips: %s against %s, **%.3f×**.\n\n" \
  "$short_total" "$short_acl" "$(echo "$short_total / $short_acl" | bc -l)" "$((total + short_total))" "$((acl_total + short_acl))" \
  "$(echo "($total + $short_total) / ($acl_total + $short_acl)" | bc -l)"
auto_total=0
for row in 104_30:0.0225 13_07:0.0120 27_06:0.0399 49_09:0.0122 49_15:0.0118 81_18:0.0495; do
  IFS=: read -r clip err <<< "$row"
  "$tool" bake "$data/acl-cmu/$clip.acl.sjson" -o "$out/acl/$clip-auto.wclip" --max-error "$err" --strip-skeleton --levels auto --coding range --quiet --report "$out/acl/$clip-auto.json"
  auto_total=$((auto_total + $(python3 -c "import json;print(json.load(open('$out/acl/$clip-auto.json'))['compressed_bytes'])")))
done
printf "With \`--levels auto\` (levels 0–4 baked, the smallest kept): %s bytes, %.3f× ACL's.\n\n" "$auto_total" "$(echo "$auto_total / $acl_total" | bc -l)"

echo "### CMU AMC clips at e_p ≤ 0.5 cm"
echo
# Motion only (the engine has the skeleton: raw_bytes counts no skeleton
# either), and with the skeleton section embedded, for tools.
"$tool" bake "$data/cmu-amc" -o "$out/amc" --ep 0.5 --strip-skeleton --coding range --quiet > "$out/amc/summary.txt"
"$tool" bake "$data/cmu-amc" -o "$out/amc-skeleton" --ep 0.5 --coding range --quiet > "$out/amc-skeleton/summary.txt"
"$tool" bake "$data/cmu-amc" -o "$out/amc-auto" --ep 0.5 --strip-skeleton --rotations auto --coding range --quiet > "$out/amc-auto/summary.txt"
"$tool" bake "$data/cmu-amc" -o "$out/amc-smallest" --ep 0.5 --strip-skeleton --rotations auto --levels auto --coding range --quiet > "$out/amc-smallest/summary.txt"
python3 - "$out/amc/bake_report.json" "$out/amc-skeleton/bake_report.json" "$out/amc-auto/bake_report.json" "$out/amc-smallest/bake_report.json" <<'PY'
import json, statistics, sys
rows = [r for r in json.load(open(sys.argv[1])) if 'ratio' in r]
with_skeleton = [r for r in json.load(open(sys.argv[2])) if 'ratio' in r]
auto = [r for r in json.load(open(sys.argv[3])) if 'ratio' in r]
smallest = [r for r in json.load(open(sys.argv[4])) if 'ratio' in r]
raw = sum(r['raw_bytes'] for r in rows); comp = sum(r['compressed_bytes'] for r in rows)
anim = sum(r['frames'] * r['animated_channels'] * 4 for r in rows)
mean = sum(r['ratio'] for r in rows) / len(rows)
ms = sum(r['bake_ms'] for r in rows) / sum(r['frames'] for r in rows)
print(f"{len(rows)} clips, {sum(r['frames'] for r in rows)} frames, k = {rows[0]['channels']} channels")
print()
print("| measure | value |")
print("|---|---|")
print(f"| mean ratio (k = all channels) | {mean:.1f} : 1 |")
print(f"| total ratio (k = all channels) | {raw/comp:.1f} : 1 |")
print(f"| total ratio (k = animated signals only) | {anim/comp:.1f} : 1 |")
print(f"| min / max ratio | {min(r['ratio'] for r in rows):.1f} / {max(r['ratio'] for r in rows):.1f} |")
print(f"| mean ratio with the skeleton section embedded | {sum(r['ratio'] for r in with_skeleton) / len(with_skeleton):.1f} : 1 |")
print(f"| worst e_p (cm) | {max(r['ep_cm'] for r in rows):.4f} |")
print(f"| bake time per frame | {ms:.3f} ms |")
print(f"| `--rotations auto`: mean ratio | {sum(r['ratio'] for r in auto) / len(auto):.1f} : 1 |")
print(f"| `--rotations auto`: total ratio | {sum(r['raw_bytes'] for r in auto) / sum(r['compressed_bytes'] for r in auto):.1f} : 1 |")
print(f"| `--rotations auto`: clips that chose rotation vectors | {sum(1 for r in auto if r['rotation_vector_joints'] > 0)} of {len(auto)} |")
print(f"| `--rotations auto`: worst e_p (cm), bake time per frame | {max(r['ep_cm'] for r in auto):.4f}, {sum(r['bake_ms'] for r in auto) / sum(r['frames'] for r in auto):.3f} ms |")
ratios = [r['ratio'] for r in smallest]
print(f"| `--rotations auto --levels auto`: mean / median / min ratio | **{sum(ratios) / len(ratios):.1f}** / {statistics.median(ratios):.1f} / {min(ratios):.1f} : 1 |")
print(f"| `--rotations auto --levels auto`: total ratio | {sum(r['raw_bytes'] for r in smallest) / sum(r['compressed_bytes'] for r in smallest):.1f} : 1 |")
levels = sorted(set(r['levels'] for r in smallest))
print(f"| `--rotations auto --levels auto`: levels chosen | " + ", ".join(f"{l}: {sum(1 for r in smallest if r['levels'] == l)} clips" for l in levels) + " |")
print(f"| `--rotations auto --levels auto`: worst e_p (cm), bake time per frame | {max(r['ep_cm'] for r in smallest):.4f}, {sum(r['bake_ms'] for r in smallest) / sum(r['frames'] for r in smallest):.3f} ms |")
PY
echo

echo "### Foot correction at the same e_p (0.5 cm)"
echo
echo "| clip | frames | bytes | bytes with foot IK | contact frames | footskate (cm) | with foot IK (cm) | max (cm) | with foot IK max (cm) |"
echo "|---|---|---|---|---|---|---|---|---|"
for f in "$data/cmu/mb2010/01_01.bvh" "$data/cmu/mb2010/02_01.bvh" "$data/cmu-amc/07/walk_03.amc" "$data/cmu-amc/35/35_01.amc" "$data/cmu-amc/02/02_01.amc"; do
  [ -f "$f" ] || continue
  clip=$(basename "${f%.*}")
  "$tool" bake "$f" -o "$out/foot/$clip.wclip" --ep 0.5 --strip-skeleton --coding range --quiet --report "$out/foot/$clip.json"
  "$tool" bake "$f" -o "$out/foot/$clip-ik.wclip" --ep 0.5 --strip-skeleton --foot-ik --coding range --quiet --report "$out/foot/$clip-ik.json"
  python3 -c "
import json;a=json.load(open('$out/foot/$clip.json'));b=json.load(open('$out/foot/$clip-ik.json'))
print('| $clip | %d | %d | %d | %d | %.3f | %.3f | %.3f | %.3f |' % (a['frames'],a['compressed_bytes'],b['compressed_bytes'],a['foot_contact_frames'],a['foot_contact_error_cm'],b['foot_contact_error_cm'],a['foot_contact_max_error_cm'],b['foot_contact_max_error_cm']))"
done
