#!/usr/bin/env bash
# The main job: set up, build (Release), render the bunny_plane scene of
# shared/data/SCENE.md through raster and write it to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPENUMBRA_BUILD_TESTS=OFF -DPENUMBRA_BUILD_BENCH=OFF > /dev/null
cmake --build build -j"$(nproc)" --target penumbra_demo
./build/pipeline/penumbra_demo --out out "$@"
