#!/usr/bin/env bash
# Frame time against resolution, per technique: the warm frames' median of
# `penumbra render --repeat 4` on the default scene at 256^2 to 2048^2, the
# frame's buffer memory (stats.json buffer_bytes), and the log-log slope of
# time against pixels (1 = linear in pixels): fitted over all the sizes, and
# between the two largest, where the per-frame and per-triangle costs no
# longer hide the per-pixel ones.
# Usage: bench/scale.sh [technique...]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${PENUMBRA:-build/pipeline/penumbra}
sizes=(256 512 1024 2048)
techniques=("$@")
[ ${#techniques[@]} -gt 0 ] || techniques=(none hard-sv hard-sm pcf accum wedge02 ssv03 ssoc07 flood04 dcs08)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '| technique |'; for s in "${sizes[@]}"; do printf ' %s² ms |' "$s"; done
printf ' slope | slope 1024²-2048² | MB at 256² | MB at 2048² |\n|---|'
for _ in "${sizes[@]}"; do printf -- '---:|'; done
printf -- '---:|---:|---:|---:|\n'
for t in "${techniques[@]}"; do
  for s in "${sizes[@]}"; do
    "$bin" render data/scenes/default.json -t "$t" --size "${s}x${s}" --out "$out/$t$s" --repeat 4 -q
    python3 -c "import json, statistics as st; d = json.load(open('$out/$t$s/stats.json'))
print($s, st.median(d['frame_seconds'][1:]) * 1e3, d['buffer_bytes'] / 2**20)"
  done | python3 -c "import sys, math
rows = [tuple(map(float, l.split())) for l in sys.stdin]
x = [math.log(r[0] * r[0]) for r in rows]; y = [math.log(r[1]) for r in rows]
mx, my = sum(x) / len(x), sum(y) / len(y)
slope = sum((a - mx) * (b - my) for a, b in zip(x, y)) / sum((a - mx) ** 2 for a in x)
last = (y[-1] - y[-2]) / (x[-1] - x[-2])
print('| $t | ' + ' | '.join('%.1f' % r[1] for r in rows) + ' | %.2f | %.2f | %.1f | %.1f |' % (slope, last, rows[0][2], rows[-1][2]))"
done
