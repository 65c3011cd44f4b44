#!/usr/bin/env bash
# The core installed for other programs (cmake/InstallCore.cmake): installs the dev
# component of BUILD into a temporary prefix, then builds tests/installer/consumer
# against it twice — with CMake's find_package(fslab) and with pkg-config's fslab.pc —
# and runs each program, which measures the built-in floor scene against its truth.
#   check_dev.sh BUILD SOURCE
set -euo pipefail
build=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix

cmake --install "$build" --component dev --prefix "$prefix" > "$work/install.log"
for f in include/fslab/core/floor/floor_pipeline.h lib/libfslab_util.a lib/cmake/fslab/fslabConfig.cmake \
         lib/cmake/fslab/fslabTargets.cmake lib/pkgconfig/fslab.pc; do
  [ -f "$prefix/$f" ] || { echo "check_dev: $f not installed" >&2; exit 1; }
done
# Nothing of the app's (binaries, desktop files) in the dev component.
if [ -e "$prefix/bin" ] || [ -e "$prefix/share/applications" ]; then
  echo "check_dev: the dev component installs the app's files" >&2; exit 1
fi

echo "== find_package(fslab)"
generator=()
command -v ninja > /dev/null && generator=(-G Ninja)
cmake -S "$src/tests/installer/consumer" -B "$work/cmake-build" "${generator[@]}" \
      -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" > "$work/configure.log" \
  || { cat "$work/configure.log" >&2; exit 1; }
cmake --build "$work/cmake-build" > "$work/build.log" || { cat "$work/build.log" >&2; exit 1; }
"$work/cmake-build/measure_floor"

echo "== pkg-config fslab"
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}"
pkg-config --exists --print-errors fslab
# shellcheck disable=SC2046
# (OpenCV's headers warn under C++20 when pkg-config names them with -I: kept in the log.)
c++ -std=c++20 -O1 "$src/tests/installer/consumer/measure_floor.cpp" -o "$work/measure_floor_pc" \
    $(pkg-config --cflags --libs fslab) 2> "$work/pc-build.log" || { cat "$work/pc-build.log" >&2; exit 1; }
"$work/measure_floor_pc"
echo "check_dev: the installed core builds and measures from CMake and from pkg-config"
