#!/usr/bin/env bash
# Two builds of penumbra on the same frames, their processes interleaved
# (this machine's speed drifts by up to 2x within an hour, so only runs
# taken side by side compare). For each technique and round, each binary
# renders the default scene at 512 x 512 with --repeat 11 --threads 2; the
# table gives, per technique and pass, the median over rounds of each run's
# warm median (frames 2..11), before and after, and the change.
# Usage: bench/compare_builds.sh BEFORE_BIN AFTER_BIN [rounds] [technique...]
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { echo "usage: bench/compare_builds.sh BEFORE_BIN AFTER_BIN [rounds] [technique...]" >&2; exit 2; }
before=$1 after=$2
shift 2
rounds=${1:-3}
shift || true
techniques=("$@")
[ ${#techniques[@]} -gt 0 ] || techniques=(none hard-sv hard-sm wedge02 ssv03 ssoc07 flood04 dcs08)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for t in "${techniques[@]}"; do
  for ((r = 0; r < rounds; ++r)); do
    for side in before after; do
      bin=$before
      [ "$side" = after ] && bin=$after
      "$bin" render data/scenes/default.json -t "$t" --size 512x512 --repeat 11 --threads 2 \
        --out "$out/$side-$t-$r" -q
    done
  done
done
python3 - "$out" "$rounds" "${techniques[@]}" <<'EOF'
import json, statistics as st, sys
out, rounds, techniques = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
def warm(side, t, r):
    d = json.load(open(f"{out}/{side}-{t}-{r}/stats.json"))
    rows = [("frame", st.median(d["frame_seconds"][1:]))]
    rows += [(p["name"], st.median(p["seconds_per_frame"][1:]))
             for p in d["passes"] if p.get("seconds_per_frame")]
    return rows
print("| technique | pass | before ms | after ms | change |")
print("|---|---|---:|---:|---:|")
for t in techniques:
    runs = {s: [warm(s, t, r) for r in range(rounds)] for s in ("before", "after")}
    names = [n for n, _ in runs["after"][0]]
    if names != [n for n, _ in runs["before"][0]]:
        sys.exit(f"compare_builds: {t}: the two builds run different passes")
    for i, name in enumerate(names):
        b = st.median(run[i][1] for run in runs["before"]) * 1e3
        a = st.median(run[i][1] for run in runs["after"]) * 1e3
        print(f"| {t} | {name} | {b:.2f} | {a:.2f} | {(a / b - 1) * 100:+.0f}% |")
EOF
