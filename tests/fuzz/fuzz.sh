#!/usr/bin/env bash
# Builds and runs the libFuzzer harnesses of tests/fuzz (docs/fuzzing.md).
#
#   fuzz.sh build DIR                  configure and build the clang fuzz folder DIR
#   fuzz.sh check DIR NAME SECONDS     NAME's regression inputs, then SECONDS of fuzzing
#                                      from its seeds (the ctest fuzz_NAME); fails on
#                                      any finding
#   fuzz.sh run DIR NAME MINUTES [libFuzzer flags...]
#                                      a long run; the corpus grows in DIR/corpus/NAME,
#                                      findings land in DIR/artifacts/NAME/
#
# Inputs are written to $TMPDIR (default /dev/shm when there is one: the round trips
# write files atomically, with an fsync each).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$(cd "$here/../.." && pwd)"

usage() { sed -n '2,13p' "$0" >&2; exit 2; }
[ $# -ge 2 ] || usage
cmd=$1 dir=$2

if [ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi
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
    [ $# -eq 4 ] || usage
    name=$3 seconds=$4
    harness "$name"
    work="$dir/check/$name"
    rm -rf "$work"
    mkdir -p "$work/corpus" "$work/artifacts"
    # Past findings one by one, at their full length (a corpus folder would cut them
    # to -max_len).
    shopt -s nullglob
    regressions=("$here/regressions/$name"/*)
    if [ ${#regressions[@]} -gt 0 ]; then
      echo "== $name: ${#regressions[@]} regression inputs"
      "$bin" "${flags[@]}" -timeout=10 -artifact_prefix="$work/artifacts/" "${regressions[@]}"
    fi
    echo "== $name: fuzzing for $seconds s from $(ls "$here/corpus/$name" | wc -l) seeds"
    # A harness with an open upstream hang (tests/fuzz/open/NAME: OpenCV 4.6's YAML parser,
    # docs/fuzzing.md) fuzzes in fork mode that counts timeouts without failing on them;
    # crashes, leaks and mismatches still fail the check.
    if [ -d "$here/open/$name" ]; then
      echo "== $name: timeouts ignored while tests/fuzz/open/$name holds an open hang"
      flags+=(-fork=1 -ignore_timeouts=1)
    fi
    "$bin" "${flags[@]}" -timeout=10 -max_total_time="$seconds" -print_final_stats=1 \
           -artifact_prefix="$work/artifacts/" "$work/corpus" "$here/corpus/$name"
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
