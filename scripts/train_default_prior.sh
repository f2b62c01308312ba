#!/usr/bin/env bash
# The default pose prior (docs/poser.md#default-prior): `wavanim train-prior`
# with its defaults on every subject of ../shared/data, written to
# build/release/share/wavanim/default.wprior, where `wavanim pose` and
# `wavanim-drag` of build/release find it (and `cmake --install` copies it).
#   bash scripts/train_default_prior.sh [DATA] [OUT]
# The sources, each person once: CMU native ASF/AMC (7 subjects) and Daz BVH
# of five more (06, 08, 09, 13, 16; 02, 03, 05 and 07 are the AMC subjects
# again), CMU 94 and 60/61 (acRNN), HDM05 (4 actors), ACCAD (3 subjects),
# retargeted onto the CMU ASF skeleton of subject 01, every subject trained
# on (--no-held-out; without it train-prior holds out every 5th subject and
# scores them: docs/pose_prior.md#defaults). About a minute on the 2-core VM.
# Licences of these sources: docs/poser.md#default-prior.
set -euo pipefail
cd "$(dirname "$0")/.."
data=${1:-../shared/data}
out=${2:-build/release/share/wavanim/default.wprior}
tool=${WAVANIM_TOOL:-build/release/bake/wavanim}
if [ ! -d "$data/cmu-amc" ]; then
  echo "train_default_prior.sh: $data/cmu-amc not found: no default prior trained (wavanim pose then needs --prior)" >&2
  exit 0
fi
mkdir -p "$(dirname "$out")"
d=$data/cmu/daz
"$tool" train-prior "$data/cmu-amc" "$data/hdm05" "$d/06" "$d/08" "$d/09" "$d/13" "$d/16" \
  "$data/cmu/daz-acrnn" "$data/accad" --training-skeleton "$data/cmu-amc/01/01.asf" \
  --no-held-out -o "$out" --quiet --report "${out%.wprior}.json"
echo "default prior: $out"
