#!/usr/bin/env bash
# The tables of docs/poser.md#results: eval-poser over every subject of
# ../shared/data with ASF/AMC ground truth (seven CMU subjects, four HDM05
# actors), each held out in turn, the priors trained on all the others plus
# the subjects that exist only as BVH (retargeted onto the test skeleton,
# their missing joints marginalised), with the defaults (three starts, K = 10,
# q = 10, background 0.2, lambda 0.5, 3000 poses per subject), each run with
# --seeds 3. One JSON per run under OUT (default build/poser_results) and a
# summary table on stdout.
#   bash scripts/poser_results.sh [DATA] [OUT] [RUNS...]
# RUNS (default all): loso cmu7 nocap crosslab trend sets truth timing cv.
# Needs build/release (bash scripts/setup.sh), or WAVANIM_TOOL; POSES test
# poses per fold (default 300). About 80 min on the 2-core VM; the timing run
# is only meaningful alone.
set -euo pipefail
cd "$(dirname "$0")/.."
data=${1:-../shared/data}
out=${2:-build/poser_results}
shift 2 || shift $# || true
runs=("$@")
[ ${#runs[@]} -gt 0 ] || runs=(loso cmu7 nocap crosslab trend sets truth timing cv)
tool=${WAVANIM_TOOL:-build/release/bake/wavanim}
poses=${POSES:-300}
mkdir -p "$out"

a=$data/cmu-amc h=$data/hdm05 d=$data/cmu/daz
cmu7=$a/01,$a/02,$a/03,$a/05,$a/07,$a/35,$a/49
hdm4=$h/bd,$h/bk,$h/dg,$h/mm
folds=$cmu7,$hdm4
# The subjects with BVH only: five CMU subjects of the Daz-friendly folder
# (02, 03, 05 and 07 there are the AMC subjects again), CMU 94 and 60/61
# (acRNN), three ACCAD subjects.
bvh=$d/06,$d/08,$d/09,$d/13,$d/16,$data/cmu/daz-acrnn/indian,$data/cmu/daz-acrnn/salsa,$data/accad/Male1,$data/accad/Female1,$data/accad/Male2
common=(--max-poses "$poses" --seeds 3 --json)

# run NAME ARGS...: one eval-poser run into OUT/NAME.json (its log beside it).
run() {
  local name=$1
  shift
  echo "== $name: eval-poser $*" >&2
  "$tool" eval-poser "$@" >"$out/$name.json" 2>"$out/$name.log"
}

for r in "${runs[@]}"; do
  case $r in
    loso) run loso --folds "$folds" --retarget "$bvh" "${common[@]}" ;;
    cmu7) run cmu7 --folds "$folds" --train-folds "$cmu7" "${common[@]}" ;;
    nocap) run nocap --folds "$folds" --retarget "$bvh" --subject-cap 0 "${common[@]}" ;;
    crosslab)
      run cmu-to-hdm05 --train "$cmu7,$bvh" --test "$hdm4" "${common[@]}"
      run hdm05-to-cmu --train "$hdm4" --test "$cmu7" "${common[@]}"
      ;;
    trend)
      # Training subjects per fold: 3 and 6 of the eleven (the test subject
      # among them trains on one fewer), the other ten, and the ten plus five
      # BVH subjects.
      run trend3 --folds "$folds" --train-folds "$a/01,$a/05,$h/bd" "${common[@]}"
      run trend6 --folds "$folds" --train-folds "$a/01,$a/02,$a/05,$a/35,$h/bd,$h/dg" "${common[@]}"
      run trend10 --folds "$folds" "${common[@]}"
      run trend15 --folds "$folds" --retarget "$d/06,$d/08,$d/09,$d/13,$d/16" "${common[@]}"
      ;;
    sets)
      for set in five three six2d; do run "set-$set" --folds "$folds" --retarget "$bvh" --constraints "$set" "${common[@]}"; done
      run six-noise1 --folds "$folds" --retarget "$bvh" --noise 1 "${common[@]}"
      ;;
    truth) run truth --folds "$folds" --retarget "$bvh" --start-from-truth "${common[@]}" ;;
    timing) run timing --folds "$folds" --retarget "$bvh" --max-poses "$poses" --json ;;
    cv)
      echo "== cv: train-prior --cv on every subject" >&2
      "$tool" train-prior "$a" "$h" "$d/06" "$d/08" "$d/09" "$d/13" "$d/16" "$data/cmu/daz-acrnn" "$data/accad" \
        --training-skeleton "$a/01/01.asf" --cv --quiet -o "$out/cv.wprior" --report "$out/cv.json" 2>"$out/cv.log"
      grep -A30 "held ll/pose" "$out/cv.log" >&2
      ;;
    *) echo "poser_results.sh: unknown run '$r'" >&2; exit 2 ;;
  esac
done

# The summary: per run and method, mean / median / p90 cm and ms median / p99;
# then per test folder of the leave-one-out runs, mean cm over the seeds (ik / ppca / mfa).
python3 - "$out" <<'EOF'
import json, os, sys
out = sys.argv[1]
for name in sorted(f[:-5] for f in os.listdir(out) if f.endswith('.json') and f != 'cv.json'):
    try:
        j = json.load(open(os.path.join(out, name + '.json')))
    except ValueError:
        continue
    for method, m in j.get('methods', {}).items():
        print(f"{name:14s} {method:6s} mean {m['mean_cm']:.2f} median {m['median_cm']:.2f} p90 {m['p90_cm']:.2f} "
              f"ms {m['ms_median']:.2f} / {m['ms_p99']:.2f}")
    folds = {}
    for f in j.get('folds', []):
        folds.setdefault(f['test'], []).append(f)
    for test, runs in folds.items():
        mean = lambda k: sum(r['mean_cm'][k] for r in runs) / len(runs)
        print(f"{name:14s} fold {os.path.basename(test)}: {mean('ik'):.2f} / {mean('ppca'):.2f} / {mean('mfa'):.2f} ({runs[0]['poses']} poses)")
EOF
