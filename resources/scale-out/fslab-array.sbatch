#!/bin/bash
# A Slurm job array over a recording (docs/scale-out.md): task I of N measures the I-th
# shard of the recording (fslab-shards range) and writes OUTDIR/part-IIII.csv, its
# per-frame CSV OUTDIR/frames-IIII.csv and its report OUTDIR/report-IIII.json.
#
#   sbatch --array=0-7 fslab-array.sbatch RECORDING OUTDIR floor --rig rig.json --params floor.json
#   sbatch --array=0-7 fslab-array.sbatch RECORDING OUTDIR objects --rig rig.json --background-left ...
#   # when all tasks are done:
#   fslab-shards merge heights.csv OUTDIR/part-*.csv
#   fslab-shards merge frames.csv OUTDIR/frames-*.csv
#
# The array must start at 0 (N is its size). Outside Slurm (a test, one machine) set
# SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT yourself. FSLAB_CLI and FSLAB_SHARDS
# name the programs if they are not on PATH.
#SBATCH --job-name=fslab
#SBATCH --cpus-per-task=2
#SBATCH --output=fslab-%A_%a.log
set -euo pipefail

if [ $# -lt 3 ]; then
  echo "usage: sbatch --array=0-(N-1) $0 RECORDING OUTDIR floor|objects OPTIONS..." >&2
  exit 2
fi
recording=$1 outdir=$2 subcommand=$3
shift 3
i=${SLURM_ARRAY_TASK_ID:?run as a Slurm job array (sbatch --array=0-N) or set SLURM_ARRAY_TASK_ID}
if [ -n "${SLURM_ARRAY_TASK_COUNT:-}" ]; then
  n=$SLURM_ARRAY_TASK_COUNT
else
  n=$((${SLURM_ARRAY_TASK_MAX:?set SLURM_ARRAY_TASK_COUNT} - ${SLURM_ARRAY_TASK_MIN:-0} + 1))
fi
cli=${FSLAB_CLI:-fslab-cli}
shards=${FSLAB_SHARDS:-fslab-shards}

range=$("$shards" range "$recording" "$n" "$i")
part=$(printf '%04d' "$i")
mkdir -p "$outdir"
echo "fslab task $i of $n: $subcommand frames $range of $recording"
exec "$cli" "$subcommand" "$@" --recording "$recording" --frames "$range" \
  --out "$outdir/part-$part.csv" --frames-out "$outdir/frames-$part.csv" --report "$outdir/report-$part.json"
