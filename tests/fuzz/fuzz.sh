#!/usr/bin/env bash
# Builds and runs the libFuzzer harnesses of tests/fuzz (docs/fuzzing.md).
#
#   fuzz.sh build DIR                  configure and build the clang fuzz folder DIR
#   fuzz.sh check DIR NAME RUNS [SEED] NAME's regression inputs, then RUNS executions of
#                                      fuzzing from its seeds with libFuzzer's -seed=SEED
#                                      (default 1): the same verdict on every run of the
#                                      same code (the ctest fuzz_NAME); fails on any
#                                      finding and ends with what reproduces it
#   fuzz.sh run DIR NAME MINUTES [libFuzzer flags...]
#                                      a long run, random seed; the corpus grows in
#                                      DIR/corpus/NAME, findings land in DIR/artifacts/NAME/
#
# Inputs are written to $TMPDIR; unset, /dev/shm when it has 256 MB free (the round trips
# write files atomically, with an fsync each), else /tmp.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$(cd "$here/../.." && pwd)"

usage() { sed -n '2,16p' "$0" >&2; exit 2; }
[ $# -ge 2 ] || usage
cmd=$1 dir=$2

if [ -z "${TMPDIR:-}" ]; then
  TMPDIR=/tmp
  # A container's /dev/shm is often 64 MB: only a roomy one is used.
  if [ -d /dev/shm ] && [ -w /dev/shm ] &&
     [ "$(df --output=avail -k /dev/shm 2>/dev/null | tail -1)" -ge $((256 * 1024)) ] 2>/dev/null; then
    TMPDIR=/dev/shm
  fi
  export TMPDIR
fi
# Leaks are findings; a UBSan report stops the run with a stack.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

harness() {
  bin="$dir/tests/fuzz/fuzz_$1"
  flags_file="$dir/tests/fuzz/fuzz_$1.flags"
  if [ ! -x "$bin" ] || [ ! -f "$flags_file" ]; then
    echo "fuzz.sh: no harness '$1' in $dir (fuzz.sh build $dir first; names: tests/fuzz/*_fuzz.cpp)" >&2
    exit 2
  fi
  read -r -a flags < "$flags_file"
}

case "$cmd" in
  build)
    [ $# -eq 2 ] || usage
    for tool in clang clang++; do
      if ! command -v "$tool" > /dev/null; then
        echo "fuzz.sh: $tool not found: the fuzz build needs clang and libclang-rt-14-dev" \
             "(installers/install-deps.sh)" >&2
        exit 1
      fi
    done
    generator=()
    command -v ninja > /dev/null && generator=(-G Ninja)
    # -O1 with assertions on (Eigen's index checks, nlohmann's): faster to build than -O3,
    # and an assertion that fails is a finding.
    cmake -S "$src" -B "$dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
          -DCMAKE_C_FLAGS_RELEASE=-O1 -DCMAKE_CXX_FLAGS_RELEASE=-O1 \
          -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DFSLAB_FUZZ=ON \
          -DFSLAB_BUILD_GUI=OFF -DFSLAB_BUILD_TESTS=OFF -DFSLAB_BUILD_BENCH=OFF
    cmake --build "$dir" --target fuzz -j"$(nproc)"
    ;;
  check)
    [ $# -eq 4 ] || [ $# -eq 5 ] || usage
    name=$3 runs=$4 seed=${5:-1}
    harness "$name"
    work="$dir/check/$name"
    rm -rf "$work"
    mkdir -p "$work/corpus" "$work/artifacts"
    log="$work/log"
    # Work folders of harnesses that are gone (fuzz_support.cpp removes them too, but not
    # in a check, whose coverage must not depend on what the temporary folder holds).
    for stale in "$TMPDIR"/fslab-fuzz-[0-9]*; do
      pid=${stale##*-}
      if [[ $pid =~ ^[0-9]+$ ]] && ! kill -0 "$pid" 2>/dev/null; then rm -rf "$stale"; fi
    done
    # The same paths on every run: the fuzzer learns from the bytes the code compares.
    export FSLAB_FUZZ_WORK_DIR="$TMPDIR/fslab-fuzz-check-$name-$(printf '%s' "$dir" | cksum | cut -d' ' -f1)"
    rm -rf "$FSLAB_FUZZ_WORK_DIR"
    set +e
    (
      # Past findings one by one, at their full length (a corpus folder would cut them
      # to -max_len).
      shopt -s nullglob
      regressions=("$here/regressions/$name"/*)
      if [ ${#regressions[@]} -gt 0 ]; then
        echo "== $name: ${#regressions[@]} regression inputs"
        "$bin" "${flags[@]}" -timeout=10 -artifact_prefix="$work/artifacts/" "${regressions[@]}" || exit 1
      fi
      # The seeds as a sorted list of files, not a folder (whose order the file system
      # picks), no corpus reloading (-reload=0), a fixed -seed and a count of runs, not a
      # time: the same inputs are tried on every run.
      seeds=$(cd "$here/corpus/$name" && LC_ALL=C ls | sed "s|^|$here/corpus/$name/|" | paste -sd, -)
      echo "== $name: fuzzing $runs runs with -seed=$seed from $(ls "$here/corpus/$name" | wc -l) seeds"
      # Without address randomisation where the system allows it: code whose path depends
      # on an address (Eigen's loops peel to the alignment of the data) covers other edges
      # from run to run.
      norandom=()
      if setarch -R true 2>/dev/null; then norandom=(setarch -R); fi
      "${norandom[@]}" "$bin" "${flags[@]}" -timeout=10 -seed="$seed" -runs="$runs" -reload=0 -print_final_stats=1 \
             -artifact_prefix="$work/artifacts/" -seed_inputs="$seeds" "$work/corpus"
    ) 2>&1 | tee "$log"
    status=${PIPESTATUS[0]}
    set -e
    rm -rf "$FSLAB_FUZZ_WORK_DIR"
    if [ "$status" -ne 0 ]; then
      # What a CI log, which shows a long output's beginning and end, needs to reproduce
      # the finding, at the end.
      echo
      echo "==== fuzz_$name failed (exit $status; seed $seed, $runs runs; full log $log)"
      grep -aE '^(SUMMARY|==[0-9]+==ERROR|ERROR: libFuzzer|terminate called|  what\(\))|runtime error:|==== fslab fuzz finding|deadly signal|^MS: |Running: |Test unit written' \
           "$log" | tail -n 20 | cut -c1-400
      shopt -s nullglob
      for artifact in "$work"/artifacts/*; do
        size=$(stat -c %s "$artifact")
        echo "---- artifact $(basename "$artifact") ($size bytes), base64 of the first 3000 bytes:"
        head -c 3000 "$artifact" | base64 -w 100
        echo "---- reproduce: base64 -d > input (the lines above), then $bin input"
      done
      if [ -z "$(ls -A "$work/artifacts")" ]; then
        echo "---- no artifact written; a regression input fails: $(grep -a 'Running: ' "$log" | tail -1)"
      fi
      exit 1
    fi
    ;;
  run)
    [ $# -ge 4 ] || usage
    name=$3 minutes=$4
    shift 4
    harness "$name"
    mkdir -p "$dir/corpus/$name" "$dir/artifacts/$name"
    "$bin" "${flags[@]}" -timeout=10 -max_total_time=$((minutes * 60)) -print_final_stats=1 \
           -artifact_prefix="$dir/artifacts/$name/" "$@" "$dir/corpus/$name" "$here/corpus/$name"
    ;;
  *)
    usage
    ;;
esac
