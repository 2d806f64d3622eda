#!/usr/bin/env bash
# README command (1): install what is missing, build, and run the main job on the
# embedded default: generate the default cave model, print its statistics, and write
# its mesh, stats and picture to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh release
mkdir -p out
./build/release/bin/cave-client model --stalactites --out out/cave.ply --stats out/cave.json --png out/cave.png
