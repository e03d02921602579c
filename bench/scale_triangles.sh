#!/usr/bin/env bash
# Frame time against triangle count, per technique: the default scene with
# its bunny replaced by a g x g grid of bunnies scaled 1/g over the same
# footprint (g = 1, 3, 10: 3,674 to 367,400 caster triangles), at 512 x 512;
# the warm frames' median of `penumbra render --repeat 3`, and the log-log
# slope of time against caster triangles between g = 3 and g = 10.
# Usage: bench/scale_triangles.sh [technique...]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${PENUMBRA:-build/pipeline/penumbra}
grids=(1 3 10)
techniques=("$@")
[ ${#techniques[@]} -gt 0 ] || techniques=(none hard-sv hard-sm pcf accum wedge02 ssv03 ssoc07 flood04 dcs08)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for g in "${grids[@]}"; do
  python3 - "$g" "$out/grid$g.json" <<'PY'
import json, os, sys
g, path = int(sys.argv[1]), sys.argv[2]
scene = json.load(open("data/scenes/default.json"))
bunny, ground = scene["objects"]
ground["mesh"] = os.path.abspath("data/meshes/plane.drc")
objects = []
for i in range(g):
    for j in range(g):
        b = json.loads(json.dumps(bunny))
        b["mesh"] = os.path.abspath("data/meshes/bunny.drc")
        b["name"] = "bunny_%d_%d" % (i, j)
        if g > 1:
            b["transform"] = {"scale": 1.0 / g,
                              "translate": [-0.5 + (i + 0.5) / g, 0.0, -0.5 + (j + 0.5) / g]}
        objects.append(b)
scene["objects"] = objects + [ground]
scene["name"] = "grid%d" % g
json.dump(scene, open(path, "w"), indent=1)
PY
done
printf '| technique |'; for g in "${grids[@]}"; do printf ' %s bunnies ms |' $((g * g)); done
printf ' slope |\n|---|'; for _ in "${grids[@]}"; do printf -- '---:|'; done; printf -- '---:|\n'
for t in "${techniques[@]}"; do
  for g in "${grids[@]}"; do
    "$bin" render "$out/grid$g.json" -t "$t" --out "$out/$t$g" --repeat 3 -q
    python3 -c "import json, statistics as st; d = json.load(open('$out/$t$g/stats.json'))
print($g * $g * 3674, st.median(d['frame_seconds'][1:]) * 1e3)"
  done | python3 -c "import sys, math
rows = [tuple(map(float, l.split())) for l in sys.stdin]
slope = math.log(rows[-1][1] / rows[-2][1]) / math.log(rows[-1][0] / rows[-2][0])
print('| $t | ' + ' | '.join('%.1f' % r[1] for r in rows) + ' | %.2f |' % slope)"
done
