#!/usr/bin/env bash
# Fill-rate figures of raster beside llvmpipe, one process per thread count
# (llvmpipe reads LP_NUM_THREADS once). Medians of 5 repetitions.
set -euo pipefail
cd "$(dirname "$0")/.."
bench=${BENCH:-build/bench/bench_raster}
for t in 1 2; do
  LP_NUM_THREADS=$t "$bench" --benchmark_filter="threads:$t/" --benchmark_repetitions=5 \
    --benchmark_report_aggregates_only=true --benchmark_min_time=0.5 "$@" 2>&1 | grep -E "median|^Run|CPU|Load"
done
