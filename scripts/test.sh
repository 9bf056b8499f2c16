#!/usr/bin/env bash
# Builds grainbridge and runs the default test suite (everything not labelled `slow`).
# GRAINBRIDGE_TESTS=all also runs the slow tests.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/deps
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DGRAINBRIDGE_WERROR=ON > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j"$(nproc)" >> build.log 2>&1 || { tail -n 80 build.log; exit 1; }
if [ "${GRAINBRIDGE_TESTS:-default}" = all ]; then
  exec ctest --test-dir build --output-on-failure -j"$(nproc)"
fi
exec ctest --test-dir build --output-on-failure -j"$(nproc)" -LE slow
