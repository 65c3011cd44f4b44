#!/usr/bin/env bash
# Installs what is needed, builds everything and runs every test (the README's second
# command). Tests that need a display run under xvfb-run (ctest label gui).
set -euo pipefail
cd "$(dirname "$0")/.."
./installers/install-deps.sh --test
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DFSLAB_BUILD_TESTS=ON -DFSLAB_BUILD_BENCH=ON
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 900
