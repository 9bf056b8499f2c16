#!/usr/bin/env bash
# Installs the dependencies, builds grainbridge and runs the main job: the default wet quick drum,
# end to end (DEM run, coarse-graining, analysis), leaving its results in out/drum-quick-wet.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/deps
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j"$(nproc)" >> build.log 2>&1 || { tail -n 80 build.log; exit 1; }
exec ./build/grainbridge demo --out out/demo
