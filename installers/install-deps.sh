#!/usr/bin/env bash
# Installs the Debian 12 packages fslab needs. Idempotent: packages already present are
# skipped; `apt-get update` runs once, and only when something is missing.
#
#   install-deps.sh          what building and running the app and fslab-cli need
#                            (installers/demo.sh, a user's build)
#   install-deps.sh --test   that and the test stack: GoogleTest, Google Benchmark, Xvfb,
#                            the fake cameras' tools, qemu for the V4L2 VM, clang for the
#                            fuzzers, the packaging checks (installers/test.sh, CI)
set -euo pipefail

with_tests=0
case "${1:-}" in
  "") ;;
  --test) with_tests=1 ;;
  *) echo "install-deps: unknown option '$1' (none, or --test)" >&2; exit 2 ;;
esac

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git ccache
  # core
  libeigen3-dev libopencv-dev libceres-dev nlohmann-json3-dev libcli11-dev libssl-dev libyaml-cpp-dev
  # capture
  libaravis-dev aravis-tools-cli libusb-1.0-0-dev libv4l-dev v4l-utils libjpeg-dev
  # GUI
  qtbase5-dev libqt5opengl5-dev libqt5svg5-dev libvtk9-dev libvtk9-qt-dev
)
test_packages=(
  # capture tests: fake GigE Vision camera processes in a network namespace, and the
  # V4L2 vivid driver in a qemu VM (tests/vm/; the kernel package is fetched by the harness)
  aravis-tools iproute2 qemu-system-x86 busybox-static time
  # tests and benchmarks; mrcal itself for the .cameramodel checks (mrcal_format_test)
  libgtest-dev libgmock-dev libbenchmark-dev xvfb xauth libgl1-mesa-dri python3-mrcal
  # fuzzing (tests/fuzz, ctest label fuzz): clang with libFuzzer and the sanitizer runtimes
  clang libclang-rt-14-dev
  # packaging checks (tests/installer), help2man for the man pages, and rsvg-convert for
  # the icon's PNGs (resources/icons/render.sh)
  dpkg-dev file appstream desktop-file-utils help2man man-db librsvg2-bin
  # scale-out: the GNU parallel recipe of docs/scale-out.md (tests/app/cli/shards_test.sh)
  parallel
  # PCL's readers of the floor's point clouds (floor_points_test: pcl_ply2pcd,
  # pcl_convert_pcd_ascii_binary)
  pcl-tools
)
[ "$with_tests" -eq 1 ] && packages+=("${test_packages[@]}")

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
