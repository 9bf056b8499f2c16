#!/usr/bin/env bash
# Installs the dependencies, builds grainbridge and runs the main job (`grainbridge demo`): six
# quick drums, dry and wet, end to end, calibrated on four and predicting the other two; results in
# out/demo. The cases run side by side on one thread each (results do not depend on the thread
# count, and on 2 cores two 1-thread runs finish sooner than one 2-thread run after another).
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/deps
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j"$(nproc)" >> build.log 2>&1 || { tail -n 80 build.log; exit 1; }
exec ./build/grainbridge demo --out out/demo --jobs "$(nproc)" --threads 1
