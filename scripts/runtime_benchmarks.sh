#!/usr/bin/env bash
# Regenerates the runtime table of docs/benchmarks.md: builds wavanim-bench
# for the compiler's baseline ISA and for x86-64-v3 (AVX2 + FMA), runs the
# runtime benchmarks on the data clips (--data, default ../shared/data) and
# prints one markdown table per build: median per item of 5 repetitions (the
# cold rows: the median call).
# Needs python3 (Debian package python3) to format the table. (-Wno-array-bounds
# for the x86-64-v3 build: GCC 12 misreads Eigen's AVX packet loads of
# 3-vectors in the baker and the poser; the default build stays warning-free.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh --bench
data=${1:-../shared/data}
filter='BM_(Sample|Blend|LocalToModel|Pipeline|Raw)'
for march in "" x86-64-v3; do
  dir=build/bench${march:+-$march}
  bash scripts/configure.sh "$dir" -DCMAKE_BUILD_TYPE=Release -DWAVANIM_BENCHMARKS=ON -DWAVANIM_BUILD_TESTS=OFF \
    -DCMAKE_CXX_FLAGS="${march:+-march=$march -Wno-array-bounds}" >/dev/null
  cmake --build "$dir" -j"$(nproc)" --target wavanim-bench >/dev/null
  "$dir"/tests/bench/wavanim-bench --data "$data" --benchmark_filter="$filter" --benchmark_repetitions=5 \
    --benchmark_report_aggregates_only=true --benchmark_format=json >"$dir/runtime.json"
  python3 - "$dir/runtime.json" "${march:-baseline (x86-64, SSE2)}" <<'PY'
import json, re, sys
runs = json.load(open(sys.argv[1]))["benchmarks"]
rows, clips, extra, asset = {}, [], {}, {}
for b in runs:
    if b.get("aggregate_name") != "median":
        continue
    name = b["run_name"].replace("/iterations:2000", "").replace("/manual_time", "")
    m = re.match(r"(BM_\w+)/([^/]+)(/\d+)?$", name)
    if not m:
        continue
    stage, clip = m.group(1) + (m.group(3) or ""), m.group(2)
    if clip not in clips:
        clips.append(clip)
    # The cold benchmarks time each call (manual time) and report its median
    # (ACL's statistic); the others the mean per item.
    if "median_ns" in b:
        per_item = b["median_ns"]
    else:
        per_item = 1e9 / b["items_per_second"] if "items_per_second" in b else b["real_time"]
    rows.setdefault(stage, {})[clip] = per_item
    if "context_bytes" in b:
        extra[clip] = b["context_bytes"]
    if "bytes" in b and stage == "BM_SamplePose":
        asset[clip] = (b["file_bytes"], b["bytes"], b["base_pose_bytes"])
print(f"\n{sys.argv[2]}\n")
print("| benchmark | " + " | ".join(clips) + " |")
print("|---|" + "---|" * len(clips))
for stage, values in rows.items():
    print(f"| `{stage}` | " + " | ".join(f"{values[c] / 1000:.2f} µs" if c in values else "" for c in clips) + " |")
ratio = lambda c: rows["BM_SamplePose"][c] / rows["BM_RawSamplePose"][c]
print("| `BM_SamplePose` / `BM_RawSamplePose` | " + " | ".join(f"{ratio(c):.2f}" for c in clips) + " |")
print("| file on disk | " + " | ".join(f"{asset[c][0]:,.0f} B" if c in asset else "" for c in clips) + " |")
print("| asset in memory | " + " | ".join(f"{asset[c][1]:,.0f} B" if c in asset else "" for c in clips) + " |")
print("| base pose (shared) | " + " | ".join(f"{asset[c][2]:,.0f} B" if c in asset else "" for c in clips) + " |")
print("| context per clip slot | " + " | ".join(f"{extra[c] / 1024:.1f} KB" if c in extra else "" for c in clips) + " |")
PY
done
