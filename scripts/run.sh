#!/usr/bin/env bash
# The main job: set up, build (Release), and run `penumbra demo`: the
# default scene (shared/data/SCENE.md's bunny_plane) rendered with every
# technique, a contact sheet and a table of time per technique in out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPENUMBRA_BUILD_TESTS=OFF -DPENUMBRA_BUILD_BENCH=OFF > /dev/null
cmake --build build -j"$(nproc)" --target penumbra
./build/pipeline/penumbra demo --out out "$@"
