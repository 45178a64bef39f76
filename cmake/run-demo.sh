#!/usr/bin/env bash
# Installs the dependencies, builds hapticd and runs the demo scene headless with the simulated glove.
# The run ends by itself and prints what it did.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${BUILD_DIR:-build}"
bash cmake/install-deps.sh
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)" --target hapticd
export CYCLONEDDS_URI="${CYCLONEDDS_URI:-<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces></General>}"
rm -rf "$build/runs/demo"
"./$build/hapticd" run scenes/demo.yaml --offline --duration 10 --record "$build/runs/demo"
"./$build/hapticd" plot "$build/runs/demo"   # PNG figures of the run: build/runs/demo/plots/
