#!/usr/bin/env bash
# ctest `capture_recording_rate` (label peer): keeps tests/core/capture/measure_recording.sh
# working and its claim honest on a short run — two fake GigE cameras at 1280x1024 Mono8,
# 30 fps, recorded for SECONDS as PGM with the fake cameras' stalls poked away
# (docs/performance.md, "Capture"). Fails unless the writer dropped nothing, at most 2 % of
# the frames arrived incomplete (none of which may reach the disk), and at least 80 % of
# the periods became pairs on disk, each row's images complete. A short run on a machine
# that may be busy with other work: on CI a packet of a loopback stream was lost while
# other tests ran beside it (hence RUN_SERIAL in CMake and the 2 %); the idle 60 s figure
# with no incomplete frame is measured, not asserted here.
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
[[ $summary =~ incomplete\ ([0-9]+)/([0-9]+) ]] || fail "no incomplete count in the summary"
incomplete=$((BASH_REMATCH[1] + BASH_REMATCH[2]))
[ "$incomplete" -le $((secs * 30 * 2 * 2 / 100)) ] ||
  fail "$incomplete of $((secs * 30 * 2)) frames incomplete (more than 2 %)"
rows=$(($(wc -l < "$out/frames.csv") - 1))
need=$((secs * 30 * 8 / 10))
[ "$rows" -ge "$need" ] || fail "$rows pairs of $((secs * 30)) periods (need $need)"
size=$((1280 * 1024))
short=$(find "$out/left" "$out/right" -name '*.pgm' -size -"${size}"c | wc -l)
[ "$short" -eq 0 ] || fail "$short image files are shorter than a 1280x1024 frame"
[ "$(ls "$out/left" | wc -l)" -eq "$rows" ] || fail "left/ does not hold one image per row"
echo "PASS: $rows pairs, every image complete, nothing dropped"
