#!/usr/bin/env bash
# ctest live_floor_peer_test: renders the demo floor scene and runs fslab-live-bench on it
# for 5 s at 640×480 (--check: pairs processed, none incomplete, every pair exact).
# Usage: live_floor_test.sh FSLAB_CLI FSLAB_LIVE_BENCH WORKDIR
set -euo pipefail
cli=$1; bench=$2; work=$3
rm -rf "$work"
"$cli" synth --scene floor --supersample 1 --out "$work/floor"
exec "$bench" --rig "$work/floor/rig.json" --left "$work/floor/left.png" --right "$work/floor/right.png" \
  --size 640x480 --seconds 5 --offline-seconds 1 --check
