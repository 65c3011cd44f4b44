#!/usr/bin/env bash
# Measures `fslab-cli record` against two fake GigE Vision cameras (docs/performance.md,
# "Capture"): both cameras in a private network namespace (root: unshare -n; otherwise
# unshare -rn), W x H Mono8 at FPS, recorded for SECONDS into OUT in FORMAT (png|pgm).
# Prints fslab-cli's summary and its CPU use. With NICE=-10 (root) the cameras and the
# recorder run at a higher priority than the rest of a busy machine.
#
# Usage: measure_recording.sh FSLAB_CLI OUT [SECONDS=60] [FORMAT=pgm] [W=1280] [H=1024] [FPS=30]
set -euo pipefail
cli=$(realpath "$1"); out=$2; secs=${3:-60}; fmt=${4:-pgm}; w=${5:-1280}; h=${6:-1024}; fps=${7:-30}
ns=(unshare -n)
[ "$(id -u)" -eq 0 ] || ns=(unshare -rn)
rm -rf "$out"
"${ns[@]}" bash -s "$cli" "$out" "$secs" "$fmt" "$w" "$h" "$fps" <<'INNER'
set -euo pipefail
cli=$1; out=$2; secs=$3; fmt=$4; w=$5; h=$6; fps=$7
ip link set lo up
ip addr add 127.0.0.2/8 dev lo
nice=(nice -n "${NICE:-0}")
"${nice[@]}" arv-fake-gv-camera-0.8 -i 127.0.0.1 -s GV01 >/dev/null 2>&1 & p1=$!
"${nice[@]}" arv-fake-gv-camera-0.8 -i 127.0.0.2 -s GV02 >/dev/null 2>&1 & p2=$!
trap 'kill -TERM $p1 $p2 2>/dev/null; wait $p1 $p2 2>/dev/null || true' EXIT
for id in Aravis-Fake-GV01 Aravis-Fake-GV02; do
  for i in $(seq 50); do arv-tool-0.8 -n $id control Width >/dev/null 2>&1 && break; sleep 0.2; done
done
"${nice[@]}" /usr/bin/time -f "cpu: %P of one core (user %U s, system %S s, wall %e s), max RSS %M kB" \
  "$cli" record --source aravis:Aravis-Fake-GV01,Aravis-Fake-GV02 --width "$w" --height "$h" --fps "$fps" \
  --pixel-format Mono8 --packet-size 8192 --image-format "$fmt" --seconds "$secs" --out "$out"
INNER
echo "rows in frames.csv: $(($(wc -l < "$out/frames.csv") - 1))"
du -sh "$out"
