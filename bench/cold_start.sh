#!/usr/bin/env bash
# The first frame of a process against the warm ones, per technique: each
# run is `penumbra render --repeat 4` in a new process at 512 x 512 on the
# default scene; prints the median over the runs of the first frame and of
# the later frames' median. Usage: bench/cold_start.sh [runs] [technique...]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${PENUMBRA:-build/pipeline/penumbra}
runs=${1:-9}
shift || true
techniques=("$@")
[ ${#techniques[@]} -gt 0 ] || techniques=(none hard-sv hard-sm wedge02 ssv03 ssoc07 flood04 dcs08)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '| technique | first frame ms | warm frame ms | first over warm |\n|---|---:|---:|---:|\n'
for t in "${techniques[@]}"; do
  for ((i = 0; i < runs; ++i)); do
    "$bin" render data/scenes/default.json -t "$t" --size 512x512 --out "$out/$t" --repeat 4 -q
    python3 -c "import json, statistics as s; f = json.load(open('$out/$t/stats.json'))['frame_seconds']
print(f[0] * 1e3, s.median(f[1:]) * 1e3)"
  done | python3 -c "import sys, statistics as s
rows = [tuple(map(float, l.split())) for l in sys.stdin]
c, w = s.median(r[0] for r in rows), s.median(r[1] for r in rows)
print('| $t | %.1f | %.1f | %+.0f%% |' % (c, w, (c / w - 1) * 100))"
done
