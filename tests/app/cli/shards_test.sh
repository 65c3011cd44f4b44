#!/usr/bin/env bash
# Scale-out (docs/scale-out.md): a recording measured in shards — by the Slurm job-array
# script run locally (one task after another, as the array's tasks would run) and by GNU
# parallel — and merged with fslab-shards gives, byte for byte, the CSVs of one run over
# the whole recording, for floor heights with landmarks whose observations are given (each
# frame's pose refined from the previous frame's) and for objects. With landmarks detected
# in the images a shard's first frame looks for them from the rig's pose instead of the
# previous frame's, so the heights agree with the whole run's to the solver's noise, not
# byte for byte (docs/scale-out.md): that bound is checked too. Also: the ranges cover
# every frame once, in order, and bad shard requests are refused.
#   shards_test.sh SOURCE_DIR FSLAB_CLI
set -euo pipefail
src=$1
export FSLAB_CLI=$2
export FSLAB_SHARDS=$src/resources/scale-out/fslab-shards
sbatch_script=$src/resources/scale-out/fslab-array.sbatch
work=$(mktemp -d "${TMPDIR:-/tmp}/fslab-shards-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

# A stereo recording of 7 frames of the built-in floor scene, indices with a gap (0..2, 5..8).
"$FSLAB_CLI" --quiet synth --scene floor --out scene
mkdir -p rec/left rec/right
echo "index,t_left_ns,t_right_ns,left,right" > rec/frames.csv
for i in 0 1 2 5 6 7 8; do
  name=$(printf '%06d.png' "$i")
  cp scene/left.png "rec/left/$name"
  cp scene/right.png "rec/right/$name"
  t=$((1700000000000000000 + i * 33333333))
  echo "$i,$t,$t,left/$name,right/$name" >> rec/frames.csv
done
echo '{"source": "synthetic:floor", "timestamps": "synthetic"}' > rec/session.json

# The ranges: in order, each non-empty, together every frame once.
[ "$("$FSLAB_SHARDS" ranges rec 3 | tr '\n' ' ')" = ":2 2:6 6: " ] || fail "ranges rec 3: $("$FSLAB_SHARDS" ranges rec 3)"
[ "$("$FSLAB_SHARDS" range rec 3 1)" = "2:6" ] || fail "range rec 3 1"
[ "$("$FSLAB_SHARDS" ranges rec 1)" = ":" ] || fail "ranges rec 1"
if "$FSLAB_SHARDS" ranges rec 8 2>err.txt; then fail "8 shards of 7 frames accepted"; fi
grep -q "holds 7 frames: at most 7 shards" err.txt || fail "message: $(cat err.txt)"
if "$FSLAB_SHARDS" range rec 3 3 2>err.txt; then fail "shard 3 of 3 accepted"; fi
grep -q "I (3) must be below N (3)" err.txt || fail "message: $(cat err.txt)"

# Each frame's pose refined from the landmarks' observations, starting from the previous frame's.
floor_args=(--rig scene/rig.json --landmarks scene/landmarks.json --observations scene/observations.json)

# One run over the whole recording.
"$FSLAB_CLI" --quiet floor "${floor_args[@]}" --recording rec --out whole.csv --frames-out whole-frames.csv

# The Slurm array's three tasks, run here one after another.
for i in 0 1 2; do
  SLURM_ARRAY_TASK_ID=$i SLURM_ARRAY_TASK_COUNT=3 bash "$sbatch_script" rec slurm floor "${floor_args[@]}" --quiet \
    > "slurm-$i.log"
done
grep -q "fslab task 1 of 3: floor frames 2:6 of rec" slurm-1.log || fail "task log: $(cat slurm-1.log)"
[ "$(tail -n +2 slurm/part-0001.csv | cut -d, -f1 | sort -un | tr '\n' ' ')" = "2 5 " ] ||
  fail "shard 1 holds frames $(tail -n +2 slurm/part-0001.csv | cut -d, -f1 | sort -un | tr '\n' ' ')"
"$FSLAB_SHARDS" merge slurm.csv slurm/part-*.csv
"$FSLAB_SHARDS" merge slurm-frames.csv slurm/frames-*.csv
cmp whole.csv slurm.csv || fail "the Slurm shards' heights differ from the whole run's"
cmp whole-frames.csv slurm-frames.csv || fail "the Slurm shards' per-frame CSV differs from the whole run's"
grep -q '"frame_range": "2:6"' slurm/report-0001.json || fail "report-0001.json has no frame_range 2:6"

# GNU parallel, 4 shards at once (the recipe of docs/scale-out.md).
if parallel --version 2>/dev/null | grep -q "GNU parallel"; then
  mkdir par
  "$FSLAB_SHARDS" ranges rec 4 |
    parallel -k --halt now,fail=1 "$FSLAB_CLI" --quiet floor "${floor_args[@]}" --recording rec --frames {} \
      --out 'par/part-{#}.csv'
  parts=()
  for i in 1 2 3 4; do parts+=("par/part-$i.csv"); done
  "$FSLAB_SHARDS" merge par.csv "${parts[@]}"
  cmp whole.csv par.csv || fail "the GNU parallel shards' heights differ from the whole run's"
else
  echo "GNU parallel not installed: its recipe not run (installers/install-deps.sh --test installs it)" >&2
fi

# Landmarks detected in the images: each valid sample's height within 2 sigma (its own
# uncertainty, the CSV's sigma column) of the whole run's (measured: 0.23 mm at most,
# 1.06 sigma: the pose from detected markers moves the heights by about their own sigma).
detect_args=(--rig scene/rig.json --landmarks scene/landmarks.json)
"$FSLAB_CLI" --quiet floor "${detect_args[@]}" --recording rec --out detect-whole.csv
dparts=()
for r in $("$FSLAB_SHARDS" ranges rec 3); do
  "$FSLAB_CLI" --quiet floor "${detect_args[@]}" --recording rec --frames "$r" --out "detect-${r/:/_}.csv"
  dparts+=("detect-${r/:/_}.csv")
done
"$FSLAB_SHARDS" merge detect-merged.csv "${dparts[@]}"
[ "$(wc -l < detect-whole.csv)" = "$(wc -l < detect-merged.csv)" ] || fail "detected landmarks: row counts differ"
paste -d, detect-whole.csv detect-merged.csv | awk -F, -v half=10 'NR > 1 {
    for (c = 1; c <= 4; c++) if ($c != $(c + half)) { print "row " NR ": frame/u/v/valid differ"; bad = 1; exit }
    if ($4 == 1) { d = $7 - $(7 + half); if (d < 0) d = -d; if (d > max) max = d; if (d / $10 > ratio) ratio = d / $10 }
  } END { if (bad) exit 1
          printf "detected landmarks: shards within %.6f m (%.2f sigma) of the whole run (Y)\n", max, ratio
          exit (ratio > 2) }' ||
  fail "detected landmarks: the shards' heights are not within 2 sigma of the whole run's"

# Objects (every frame on its own): three frames of the road scene in two shards.
"$FSLAB_CLI" --quiet synth --scene road --out road
"$FSLAB_CLI" --quiet synth --scene road-background --out road-bg
mkdir -p orec/left orec/right
echo "index,t_left_ns,t_right_ns,left,right" > orec/frames.csv
for i in 0 1 2; do
  name=$(printf '%06d.png' "$i")
  cp road/left.png "orec/left/$name"
  cp road/right.png "orec/right/$name"
  echo "$i,$((1000 + i)),$((1000 + i)),left/$name,right/$name" >> orec/frames.csv
done
echo '{"source": "synthetic:road"}' > orec/session.json
objects_args=(--rig road/rig.json --background-left road-bg/left.png --background-right road-bg/right.png)
"$FSLAB_CLI" --quiet objects "${objects_args[@]}" --recording orec --out objects-whole.csv --frames-out objects-frames.csv
for i in 0 1; do
  SLURM_ARRAY_TASK_ID=$i SLURM_ARRAY_TASK_COUNT=2 bash "$sbatch_script" orec oslurm objects "${objects_args[@]}" --quiet \
    > /dev/null
done
"$FSLAB_SHARDS" merge objects-merged.csv oslurm/part-*.csv
"$FSLAB_SHARDS" merge objects-frames-merged.csv oslurm/frames-*.csv
cmp objects-whole.csv objects-merged.csv || fail "the objects shards differ from the whole run"
cmp objects-frames.csv objects-frames-merged.csv || fail "the objects shards' per-frame CSV differs from the whole run's"
[ "$(tail -n +2 objects-whole.csv | wc -l)" -ge 3 ] || fail "objects: fewer than one object per frame"

# Parts of different runs are not merged; a range outside the recording is named.
head -n 1 whole-frames.csv > other.csv
if "$FSLAB_SHARDS" merge bad.csv slurm/part-0000.csv other.csv 2>err.txt; then fail "mixed headers merged"; fi
grep -q "other.csv: its header is not" err.txt || fail "message: $(cat err.txt)"
[ ! -e bad.csv ] || fail "a refused merge wrote its output"
set +e
"$FSLAB_CLI" floor "${floor_args[@]}" --recording rec --frames 3:5 --out x.csv 2>err.txt
code=$?
set -e
[ $code = 2 ] || fail "--frames 3:5 (no frame) exit $code"
grep -q -- "--frames 3:5: .*frames.csv has no frame in it (its frames are 0 to 8)" err.txt || fail "message: $(cat err.txt)"
echo "shards_test: whole run = Slurm shards = GNU parallel shards ($(wc -l < whole.csv) lines)"
