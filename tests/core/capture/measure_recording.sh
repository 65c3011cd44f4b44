#!/usr/bin/env bash
# Measures `fslab-cli record` against two fake GigE Vision cameras (docs/performance.md,
# "Capture"): both cameras in a private network namespace (root: unshare -n; otherwise
# unshare -rn), W x H Mono8 at FPS, recorded for SECONDS into OUT in FORMAT (png|pgm).
# Prints fslab-cli's summary and its CPU use. With NICE=-10 (root) the cameras and the
# recorder run at a higher priority than the rest of a busy machine.
#
# POKE_MS=N sends a GVCP discovery packet to each fake camera every N ms while recording.
# It works around a timing bug of arv-fake-gv-camera-0.8 (docs/performance.md, "Capture"):
# its frame loop computes `(guint64 next_frame_us - now_us) / 1000` as the poll timeout;
# when the frame time passes between its loop check and that line the difference wraps,
# the timeout is clamped to 100 ms, and the camera sleeps three frame periods unless a
# packet arrives on its control socket. A discovery packet is such a packet; the camera
# answers it and sends the frame it owes. Real cameras need nothing of the kind.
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
p3=
tmp=$(mktemp -d)
trap 'kill -TERM $p3 $p1 $p2 2>/dev/null; wait $p1 $p2 2>/dev/null || true; rm -rf "$tmp"' EXIT
for id in Aravis-Fake-GV01 Aravis-Fake-GV02; do
  for i in $(seq 50); do arv-tool-0.8 -n $id control Width >/dev/null 2>&1 && break; sleep 0.2; done
done
if [ -n "${POKE_MS:-}" ]; then
  # GVCP DISCOVERY_CMD (key 0x42, flags 0x01 = acknowledge, command 0x0002, length 0, id 1),
  # sent with bash's /dev/udp (no fork per packet); `read -t` on an empty FIFO is the sleep.
  mkfifo "$tmp/idle"
  (
    exec 8<>"$tmp/idle"
    interval=$(printf '0.%03d' "$POKE_MS")
    # Not before the first frame is recorded: packets during the camera's set-up made the
    # fake camera send a few broken frames (counted as incomplete, none recorded).
    until [ -f "$out/frames.csv" ] && [ "$(wc -l < "$out/frames.csv")" -ge 2 ]; do
      read -r -t 0.01 -u 8 || true
    done
    while :; do
      printf '\x42\x01\x00\x02\x00\x00\x00\x01' >/dev/udp/127.0.0.1/3956 || true
      printf '\x42\x01\x00\x02\x00\x00\x00\x01' >/dev/udp/127.0.0.2/3956 || true
      read -r -t "$interval" -u 8 || true
    done
  ) & p3=$!
  echo "poking both cameras' GVCP ports every $POKE_MS ms from the first recorded frame on"
fi
"${nice[@]}" /usr/bin/time -f "cpu: %P of one core (user %U s, system %S s, wall %e s), max RSS %M kB" \
  "$cli" record --source aravis:Aravis-Fake-GV01,Aravis-Fake-GV02 --width "$w" --height "$h" --fps "$fps" \
  --pixel-format Mono8 --packet-size 8192 --image-format "$fmt" --seconds "$secs" --out "$out"
INNER
echo "rows in frames.csv: $(($(wc -l < "$out/frames.csv") - 1))"
du -sh "$out"
