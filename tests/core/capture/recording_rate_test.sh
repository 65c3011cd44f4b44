#!/usr/bin/env bash
# ctest `capture_recording_rate` (label peer): keeps tests/core/capture/measure_recording.sh
# working and its claim honest on a short run — two fake GigE cameras at 1280x1024 Mono8,
# 30 fps, recorded for SECONDS as PGM with the fake cameras' stalls poked away
# (docs/performance.md, "Capture"). Fails unless the writer dropped nothing, no frame was
# incomplete, and at least 80 % of the periods became pairs on disk, each row's images
# complete (a short run on a machine busy with other tests: the 60 s figure is measured,
# not asserted here).
#
# Usage: recording_rate_test.sh FSLAB_CLI [SECONDS=5]
set -euo pipefail
cli=$1; secs=${2:-5}
here=$(cd "$(dirname "$0")" && pwd)
out=$(mktemp -d)/rec
trap 'rm -rf "$(dirname "$out")"' EXIT
log=$(POKE_MS=5 "$here/measure_recording.sh" "$cli" "$out" "$secs" pgm 1280 1024 30 2>&1) || {
  echo "$log"; echo "FAIL: the recording did not run"; exit 1; }
summary=$(grep "pairs written (" <<<"$log" | tail -1)
echo "$summary"
fail() { echo "FAIL: $*"; exit 1; }
[[ $summary =~ \(0\ dropped\ by\ the\ writer\) ]] || fail "the writer dropped frames"
[[ $summary =~ incomplete\ 0/0 ]] || fail "incomplete frames"
rows=$(($(wc -l < "$out/frames.csv") - 1))
need=$((secs * 30 * 8 / 10))
[ "$rows" -ge "$need" ] || fail "$rows pairs of $((secs * 30)) periods (need $need)"
size=$((1280 * 1024))
short=$(find "$out/left" "$out/right" -name '*.pgm' -size -"${size}"c | wc -l)
[ "$short" -eq 0 ] || fail "$short image files are shorter than a 1280x1024 frame"
[ "$(ls "$out/left" | wc -l)" -eq "$rows" ] || fail "left/ does not hold one image per row"
echo "PASS: $rows pairs, every image complete, nothing dropped"
