#!/usr/bin/env bash
# The leave-one-subject-out tables of docs/poser.md#results: eval-poser
# --folds over the CMU ASF/AMC subjects, for every constraint set, with and
# without 1 cm noise on six points, with the defaults (three starts, K = 10,
# q = 10, background 0.2, lambda 0.5). Extra arguments go to every run
# (e.g. --max-poses 150, --mirror). The last run adds the rows of another rig
# (rig-ik, rig-mfa: docs/poser.md#other-rigs).
#   bash scripts/poser_results.sh [DATA] [EXTRA ARGS...]
# Needs build/release (bash scripts/setup.sh), or WAVANIM_TOOL. About 4 min a
# set on one core of the 2-core VM; the timings are only meaningful alone.
set -euo pipefail
cd "$(dirname "$0")/.."
data=${1:-../shared/data}
shift || true
extra=("$@")
tool=${WAVANIM_TOOL:-build/release/bake/wavanim}
a=$data/cmu-amc
folds=$a/01,$a/02,$a/03,$a/05,$a/07,$a/35,$a/49
for run in "six 0" "six 1" "five 0" "three 0" "six2d 0"; do
  read -r set noise <<<"$run"
  echo "== --constraints $set --noise $noise ${extra[*]}"
  "$tool" eval-poser --folds "$folds" --constraints "$set" --noise "$noise" "${extra[@]}" 2> >(grep "mean cm" >&2)
done
# Another rig: CMU subject 01's Motionbuilder BVH converted to glTF (quaternion
# joints, its own names and proportions); the test poses retargeted onto it.
mkdir -p build
rig=build/poser_results_rig.glb
"$tool" convert "$data"/cmu/mb2010/01_01.bvh -o "$rig" >/dev/null
echo "== --constraints six --rig $rig ${extra[*]}"
"$tool" eval-poser --folds "$folds" --constraints six --rig "$rig" "${extra[@]}" 2> >(grep "mean cm" >&2)
