#!/usr/bin/env bash
# Installs what is needed, builds, and starts the app on the built-in demo scene (the
# README's first command). Extra arguments go to fslab (e.g. --screenshot out.png).
set -euo pipefail
cd "$(dirname "$0")/.."
./installers/install-deps.sh
# The app alone: no test stack needed (installers/test.sh turns the tests back on).
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DFSLAB_BUILD_TESTS=OFF -DFSLAB_BUILD_BENCH=OFF
cmake --build build -j"$(nproc)" --target fslab
exec ./build/app/gui/fslab --demo "$@"
