#!/usr/bin/env bash
# The cost table of docs/security.md: generates the hostile inputs (python3)
# in a scratch folder and times the tool on each (/usr/bin/time, Debian's
# `time` package: elapsed seconds and peak RSS).
#   bash scripts/hostile_input_costs.sh [build/release/bake/wavanim]
set -euo pipefail
cd "$(dirname "$0")/.."
tool=$(realpath "${1:-build/release/bake/wavanim}")
[ -x /usr/bin/time ] || { echo "needs /usr/bin/time (apt-get install time)"; exit 2; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
python3 - "$dir" <<'PY'
import json, os, sys
d = sys.argv[1]
def w(name, text): open(os.path.join(d, name), 'w').write(text)
w('deep.gltf', '{"asset":{"version":"2.0"},"extras":' + '[' * 20000 + ']' * 20000 + '}')
w('frames.bvh', 'HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 0\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\nMOTION\nFrames: 999999999999\nFrame Time: 0.01\n')
def asf(n, chain, dofs):
    s = (':version 1.10\n:name x\n:units\n  length 0.45\n  angle deg\n:root\n  order TX TY TZ RX RY RZ\n  axis XYZ\n'
         '  position 0 0 0\n  orientation 0 0 0\n:bonedata\n')
    for i in range(n):
        s += '  begin\n    id %d\n    name b%d\n    direction 0 1 0\n    length 1\n    axis 0 0 0 XYZ\n%s  end\n' % (i + 1, i, '    dof rx ry rz\n' if dofs else '')
    s += ':hierarchy\n  begin\n'
    s += ('    root b0\n' + ''.join('    b%d b%d\n' % (i, i + 1) for i in range(n - 1))) if chain else '    root ' + ' '.join('b%d' % i for i in range(n)) + '\n'
    return s + '  end\n'
w('wide.asf', asf(1000, False, True))
w('wide_01.amc', ':FULLY-SPECIFIED\n:DEGREES\n' + ''.join('%d\n' % i for i in range(1, 200001)))
w('deep.asf', asf(40000, True, False))
w('numbers.acl.sjson', 'version = 1\nclip = { name = "x" num_samples = 1 sample_rate = 30 error_threshold = 0.01 }\n'
  'bones = [ { name = "a" parent = "" } ]\nz = [' + '1,' * 32000000 + ']\n')
n = 60000
b = ['HIERARCHY', 'ROOT r', '{', 'OFFSET 0 0 0', 'CHANNELS 3 Xrotation Yrotation Zrotation']
for i in range(n): b += ['JOINT j%d' % i, '{', 'OFFSET 0 1 0', 'CHANNELS 3 Xrotation Yrotation Zrotation', 'End Site', '{', 'OFFSET 0 1 0', '}', '}']
b += ['}', 'MOTION', 'Frames: 2', 'Frame Time: 0.01', ' '.join(['0'] * (3 * (n + 1))), ' '.join(['1'] * (3 * (n + 1)))]
w('wide.bvh', '\n'.join(b) + '\n')
nodes = [{'name': 'n%d' % i, 'children': [i + 1], 'translation': [0, 0.01, 0]} for i in range(n - 1)] + [{'name': 'n%d' % (n - 1)}]
w('chain.gltf', json.dumps({'asset': {'version': '2.0'}, 'nodes': nodes, 'skins': [{'joints': list(range(n))}], 'scenes': [{'nodes': [0]}]}))
PY
run() {  # label, then the tool's arguments: prints time, peak RSS, exit code and the first line of stderr
  local label=$1 rc=0
  shift
  /usr/bin/time -o "$dir/time" -f "%e s, %M KB" "$tool" "$@" >/dev/null 2>"$dir/err" || rc=$?
  printf '%-32s %-9s %-20s exit %d  %s\n' "$label" "$1" "$(cat "$dir/time" | tail -1)" "$rc" "$(head -1 "$dir/err" | cut -c1-120)"
}
cd "$dir"
run "glTF extras 20000 deep" inspect deep.gltf
run "BVH no channels, 10^12 frames" inspect frames.bvh
run "AMC frame numbers, 1000 bones" inspect wide_01.amc --asf wide.asf
run "ACL 32 M-number array" inspect numbers.acl.sjson
run "BVH 60000 siblings" inspect wide.bvh
run "BVH 60000 siblings" convert wide.bvh -o wide.glb
run "glTF chain of 60000" inspect chain.gltf
run "glTF chain of 60000" bake chain.gltf -o chain.wclip --quiet
run "glTF chain of 60000" retarget chain.gltf --onto chain.gltf -o r.glb
run "ASF chain of 40000" convert deep.asf -o deep.bvh
