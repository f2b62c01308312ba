#!/usr/bin/env bash
# make_inputs.sh TOOL DIR: the inputs of the C API tests: the demo walk baked
# with root motion, foot markers and two events (walk.wclip) and a small prior (walk.wprior).
set -euo pipefail
tool=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir"
"$tool" demo --export-only --frames 240 --output-dir "$dir" >/dev/null
printf '{"events": [{"time": 0.5, "name": "footstep"}, {"time": 0.25, "name": "foot_down_l", "kind": "sync"}]}\n' >"$dir/events.json"
"$tool" bake "$dir/walk.bvh" -o "$dir/walk.wclip" --max-error 0.05 --root-motion planar --foot-markers --events "$dir/events.json" --quiet
"$tool" train-prior "$dir/walk.bvh" -o "$dir/walk.wprior" --components 2 --factors 2 --iterations 10 --quiet
