#!/usr/bin/env bash
# The tables of docs/capture.md: synthetic depth-camera captures of held-out
# CMU clips (subjects used for nothing else in the run: 94 and 60 dance, 13
# everyday with a crouch, 06 basketball with turns, 09 run, 16 jump),
# 10 000 surface points per frame with 75 % dropped, noise 0 / 0.5 / 1 cm,
# 240 frames at 30 Hz each; ARTICP against its ablation and rigid ICP, then
# the stream at 0 / 25 / 100 % residuals against Draco at equal D1 PSNR.
# Run on a quiet machine (the fps column is single-threaded wall time).
#   bash scripts/capture_results.sh [OUT.json]      (about 15 minutes)
set -euo pipefail
cd "$(dirname "$0")/.."
data=${WAVANIM_DATA:-../shared/data}
out=${1:-build/release/capture_results.json}
cmake --build build/release --target wavanim >/dev/null
c=$data/cmu
build/release/bake/wavanim eval-cloud \
  "$c/daz-acrnn/indian/04.bvh" "$c/daz-acrnn/salsa/03.bvh" "$c/daz/13/13_13.bvh" "$c/daz/06/06_01.bvh" "$c/daz/09/09_01.bvh" "$c/daz/16/16_02.bvh" \
  --first 5 --frames 240 --fps 30 --points 10000 --drop 0.75 --noise 0,0.5,1 --methods articulated,no-global,rigid --residuals 0,25,100 \
  --json "$out"
