#!/usr/bin/env bash
# cli_identity.sh BASE_CLI NEW_CLI: runs two fslab-cli binaries over the built-in scenes
# with the same arguments, each in a folder of its own, and compares every output byte for
# byte (exit 0: identical; 1: the differing files are listed; 2: bad usage). For a refactor
# that must not change behaviour (issue 14): BASE_CLI is the binary before, NEW_CLI after.
#
# What runs (about a minute on 2 cores): synth (floor, road, road-background); pose from
# observations and from detected markers; floor on a pair (every output), with landmarks
# (given and detected), on a stereo recording (--frames-out, landmarks per frame), on a
# mixed recording (with detected landmarks); objects on a pair, a mixed frame and a
# recording; calibrate from OpenCV's point files (stereo) and from a few of the ROS images
# (one camera); convert between the calibration formats; and a few refused inputs (their
# exit codes and messages). Each command's exit code and stderr are compared too.
#
# The inputs every command reads are made once, by BASE_CLI's synth (and, for the mixed
# frames, interleaved here), and read by both binaries from the same absolute paths;
# each binary writes under its own folder with the same relative paths, so the reports'
# input paths agree. Normalised before comparing, because they are run-dependent:
#   - report JSON: `created` (the wall-clock time) and every number whose key ends in
#     `_ms` (`timings_ms` and the objects' `per_frame[].total_ms`);
#   - stderr: "\r" progress updates (only the last of each line is kept, without the blanks
#     that padded it over a longer update) and a number
#     followed by " ms" or " s" (timings: "rendered floor in 4.5 s", "objects ... 12 ms").
# Nothing else is normalised. Set KEEP=1 to keep the work folder (its path is printed).
set -u

if [ $# -ne 2 ] || [ ! -x "$1" ] || [ ! -x "$2" ]; then
  echo "usage: $0 BASE_CLI NEW_CLI (two fslab-cli executables)" >&2
  exit 2
fi
BASE=$(readlink -f "$1")
NEW=$(readlink -f "$2")
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
DATA="$ROOT/tests/data/calib"
WORK=$(mktemp -d "${TMPDIR:-/tmp}/cli_identity.XXXXXX")
if [ "${KEEP:-0}" = 1 ]; then echo "work folder: $WORK" >&2; else trap 'rm -rf "$WORK"' EXIT; fi
IN="$WORK/in"
mkdir -p "$IN" "$WORK/base" "$WORK/new"

# --- Inputs, made once -------------------------------------------------------------
# Each command runs as `run NAME ARGS...` for both binaries (below); synth's outputs are
# compared like every other and BASE_CLI's become the inputs of the rest.
run() {
  local name=$1
  shift
  for side in base new; do
    local bin=$BASE
    [ $side = new ] && bin=$NEW
    mkdir -p "$WORK/$side/$name"
    (cd "$WORK/$side/$name" && "$bin" "$@" >stdout.txt 2>stderr.raw; echo $? >exit_code.txt)
  done
}

for scene in floor road road-background; do
  run "synth-$scene" synth --scene "$scene" --out scene
  cp -r "$WORK/base/synth-$scene/scene" "$IN/$scene"
done

# Mixed frames (docs/formats.md, "mixed frame": the left camera in the even rows), as PGM
# so that no image library is needed here: the PNGs (8-bit grey, as synth writes them)
# are decoded with zlib and their rows interleaved.
python3 - "$IN" <<'EOF'
import os, struct, sys, zlib

def read_png(path):
    data = open(path, 'rb').read()
    pos, idat, w, h = 8, b'', 0, 0
    while pos < len(data):
        n, kind = struct.unpack('>I4s', data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b'IHDR':
            w, h, depth, colour = struct.unpack('>IIBB', body[:10])
            assert depth == 8 and colour == 0, path + ': not 8-bit grey'
        elif kind == b'IDAT':
            idat += body
        pos += 12 + n
    raw, rows, prev = zlib.decompress(idat), [], bytearray(w)
    for y in range(h):
        f, line = raw[y * (w + 1)], bytearray(raw[y * (w + 1) + 1:(y + 1) * (w + 1)])
        for x in range(w):
            a = line[x - 1] if x else 0
            b, c = prev[x], (prev[x - 1] if x else 0)
            if f == 1: line[x] = (line[x] + a) & 255
            elif f == 2: line[x] = (line[x] + b) & 255
            elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, rows

def write_mixed(left, right, path):
    w, h, l = read_png(left)
    _, _, r = read_png(right)
    with open(path, 'wb') as out:
        out.write(b'P5\n%d %d\n255\n' % (w, h))
        for y in range(h):
            out.write(l[y] if y % 2 == 0 else r[y])

root = sys.argv[1]
for scene in ('floor', 'road', 'road-background'):
    write_mixed(f'{root}/{scene}/left.png', f'{root}/{scene}/right.png', f'{root}/{scene}/mixed.pgm')
EOF
[ -f "$IN/floor/mixed.pgm" ] || { echo "$0: could not make the mixed frames" >&2; exit 1; }

# A stereo recording of the floor (two frames, the rendered pair) and a mixed one.
rec="$IN/floor-rec"
mkdir -p "$rec/left" "$rec/right"
printf 'index,t_left_ns,t_right_ns,left,right\n' >"$rec/frames.csv"
for i in 0 1; do
  cp "$IN/floor/left.png" "$rec/left/00000$i.png"
  cp "$IN/floor/right.png" "$rec/right/00000$i.png"
  printf '%s,%s,%s,left/00000%s.png,right/00000%s.png\n' $i $((1700000000000000000 + i * 100000000)) \
    $((1700000000000000000 + i * 100000000)) $i $i >>"$rec/frames.csv"
done
printf '{"mixed": false}\n' >"$rec/session.json"
mrec="$IN/floor-mixed-rec"
mkdir -p "$mrec/mixed"
printf 'index,t_ns,mixed\n' >"$mrec/frames.csv"
for i in 0 1; do
  cp "$IN/floor/mixed.pgm" "$mrec/mixed/00000$i.pgm"
  printf '%s,%s,mixed/00000%s.pgm\n' $i $((1700000000000000000 + i * 100000000)) $i >>"$mrec/frames.csv"
done
printf '{"mixed": true, "swap_fields": false}\n' >"$mrec/session.json"
orec="$IN/road-rec"
mkdir -p "$orec"
printf 'index,t_left_ns,t_right_ns,left,right\n0,0,0,road/left.png,road/right.png\n1,1,1,bg/left.png,bg/right.png\n' \
  >"$orec/frames.csv"
mkdir -p "$orec/road" "$orec/bg"
cp "$IN/road/left.png" "$IN/road/right.png" "$orec/road/"
cp "$IN/road-background/left.png" "$IN/road-background/right.png" "$orec/bg/"
printf '{"mixed": false}\n' >"$orec/session.json"
# Floor parameters with a smaller target area, and a broken copy.
printf '{"format": "fslab.floor.v1", "target_area": {"center": [-0.4, 0.0, -1.0], "width": 1.2, "length": 1.5, "direction_deg": 10.0}, "cost": "zncc", "corr_thresh": 0.5}\n' \
  >"$IN/floor-params.json"
printf '{"format": "fslab.floor.v1", "target_area": {"center": [-0.4, 0.0, -1.0], "width": -1, "length": 2.0, "direction_deg": 0.0}}\n' >"$IN/bad-params.json"

# --- The commands ------------------------------------------------------------------
F="$IN/floor"
R="$IN/road"
B="$IN/road-background"
JY="$DATA/opencv_fisheye_calib3_stereo_from_JY"
ROS="$DATA/ros_image_pipeline_pr439_fisheye_stereo"

run pose-observations pose --rig "$F/rig.json" --landmarks "$F/landmarks.json" --observations "$F/observations.json" \
  --out rig.json --report report.json
run pose-detect pose --rig "$F/rig.json" --landmarks "$F/landmarks.json" --left "$F/left.png" --right "$F/right.png" \
  --independent --out rig.json --report report.json

run floor-pair floor --rig "$F/rig.json" --left "$F/left.png" --right "$F/right.png" --out heights.csv \
  --grid-out grid.csv --report report.json --rectified-left rect-left.png --rectified-right rect-right.png \
  --disparity disparity.png --rig-out rig.json
run floor-params floor --rig "$F/rig.json" --left "$F/left.png" --right "$F/right.png" --params "$IN/floor-params.json" \
  --out heights.csv --report report.json
run floor-landmarks floor --rig "$F/rig.json" --left "$F/left.png" --right "$F/right.png" \
  --landmarks "$F/landmarks.json" --observations "$F/observations.json" --out heights.csv --report report.json \
  --rig-out rig.json
run floor-detect floor --rig "$F/rig.json" --left "$F/left.png" --right "$F/right.png" --landmarks "$F/landmarks.json" \
  --out heights.csv --report report.json --rig-out rig.json
run floor-recording floor --rig "$F/rig.json" --recording "$rec" --landmarks "$F/landmarks.json" \
  --observations "$F/observations.json" --out heights.csv --frames-out frames.csv --report report.json
run floor-mixed floor --rig "$F/rig.json" --recording "$mrec" --out heights.csv --frames-out frames.csv \
  --report report.json
run floor-mixed-detect floor --rig "$F/rig.json" --recording "$mrec" --landmarks "$F/landmarks.json" --independent \
  --out heights.csv --report report.json --rig-out rig.json

run objects-pair objects --rig "$R/rig.json" --left "$R/left.png" --right "$R/right.png" --background-left "$B/left.png" \
  --background-right "$B/right.png" --out objects.csv --points-out points.ply --report report.json
run objects-mixed objects --rig "$R/rig.json" --mixed "$R/mixed.pgm" --background-mixed "$B/mixed.pgm" --out objects.csv \
  --points-out points.ply --report report.json
run objects-recording objects --rig "$R/rig.json" --recording "$orec" --background-left "$B/left.png" \
  --background-right "$B/right.png" --out objects.csv --frames-out frames.csv --report report.json

run calibrate-points calibrate --model kannala_brandt --points-left "$JY/left.xml" --points-right "$JY/right.xml" \
  --object-points "$JY/object.xml" --image-size 1280x800 --out rig.json --report report.json
run calibrate-images calibrate --model equidistant --images-right "$ROS/right-00[0-1]*.png" \
  --board checkerboard:8x6:0.039 --out rig.json --report report.json

K="$WORK/base/calibrate-points/rig.json"  # kannala_brandt: has an OpenCV and a Kalibr form
run convert-opencv convert --in "$K" --out rig.yaml
run convert-kalibr convert --in "$K" --out camchain.yaml
run convert-back convert --in "$WORK/base/convert-opencv/rig.yaml" --out rig.json
run convert-ocam convert --in "$ROOT/tests/data/ocamcalib_fisheye_sample/calib_results_fisheye.txt" --out rig.json

# Refused inputs: the exit code and the message.
run refuse-floor-both floor --rig "$F/rig.json" --left "$F/left.png" --right "$F/right.png" --recording "$rec" --out h.csv
run refuse-floor-params floor --rig "$F/rig.json" --left "$F/left.png" --right "$F/right.png" \
  --params "$IN/bad-params.json" --out h.csv
run refuse-objects-background objects --rig "$R/rig.json" --left "$R/left.png" --right "$R/right.png" --out o.csv
run refuse-calibrate-model calibrate --model fancy --points-left "$JY/left.xml" --object-points "$JY/object.xml" \
  --image-size 1280x800 --out rig.json
run refuse-convert-model convert --in "$F/rig.json" --out rig.yaml

# --- Normalise and compare -----------------------------------------------------------
python3 - "$WORK/base" "$WORK/new" <<'EOF'
import json, os, re, sys

def clear_ms(node):
    if isinstance(node, dict):
        for k, v in node.items():
            if k.endswith('_ms') and isinstance(v, (int, float)) and not isinstance(v, bool):
                node[k] = 0
            elif k == 'timings_ms' and isinstance(v, dict):
                node[k] = {key: 0 for key in v}
            else:
                clear_ms(v)
    elif isinstance(node, list):
        for v in node:
            clear_ms(v)

for side in sys.argv[1:]:
    for folder, _, files in os.walk(side):
        for name in files:
            path = os.path.join(folder, name)
            if name == 'stderr.raw':
                text = open(path, 'rb').read().decode('utf-8', 'replace')
                text = '\n'.join(line.split('\r')[-1].rstrip(' ') for line in text.split('\n'))
                text = re.sub(r'[-+0-9.e]+ (ms|s)\b', r'<t> \1', text)
                open(os.path.join(folder, 'stderr.txt'), 'w').write(text)
                os.remove(path)
            elif name.endswith('.json'):
                try:
                    doc = json.load(open(path))
                except ValueError:
                    continue
                if isinstance(doc, dict) and 'subcommand' in doc and 'created' in doc:  # a --report
                    doc['created'] = '<created>'
                    clear_ms(doc)
                    open(path, 'w').write(json.dumps(doc, indent=2, sort_keys=True) + '\n')
EOF

cd "$WORK"
differ=$( (cd base && find . -type f; cd ../new && find . -type f) | sort -u | while read -r f; do
  cmp -s "base/$f" "new/$f" || echo "${f#./}"
done)
if [ -n "$differ" ]; then
  echo "cli_identity: the outputs differ ($BASE vs $NEW):"
  echo "$differ" | sed 's/^/  /'
  [ "${KEEP:-0}" = 1 ] || echo "(KEEP=1 keeps $WORK to look at them)"
  exit 1
fi
count=$(cd base && find . -type f | wc -l)
echo "cli_identity: $count files identical ($BASE vs $NEW)"
exit 0
