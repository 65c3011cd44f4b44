#!/usr/bin/env bash
# Runs a host-built test program inside a qemu VM whose kernel has the vivid V4L2 test
# driver (notes.md): the VM mounts the host's / read-only over 9p and runs the program
# there against /dev/video*. Exit: the program's exit code; 77 (skip) when qemu, busybox
# or the kernel package cannot be had.
#
# Usage: run-vm-test.sh CACHE_DIR "VIVID_ARGS" PROGRAM [ARGS...]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
cache="$1"; vivid_args="$2"; shift 2
"$here/prepare-vm.sh" "$cache" || exit $?

out=$(mktemp -d "${TMPDIR:-/tmp}/fslab-vm.XXXXXX")
trap 'rm -rf "$out"' EXIT
printf '%s\n' "$vivid_args" > "$out/vivid.args"
printf '%q ' "$@" > "$out/cmd"
chmod 777 "$out"

set +e
# KVM cannot run a stock kernel here: software emulation, standard pc machine,
# direct boot of the uncompressed kernel (notes.md).
timeout 480 qemu-system-x86_64 -accel tcg -machine pc -cpu max -m 1536 -smp 1 \
  -kernel "$cache/vmlinux" -initrd "$cache/initramfs.cpio.gz" \
  -append "console=ttyS0 panic=-1 quiet loglevel=3" \
  -nographic -no-reboot -monitor none -serial "file:$out/console.log" \
  -fsdev local,id=hostfs,path=/,security_model=none,readonly=on,multidevs=remap \
  -device virtio-9p-pci,fsdev=hostfs,mount_tag=host \
  -fsdev local,id=outfs,path="$out",security_model=none,multidevs=remap \
  -device virtio-9p-pci,fsdev=outfs,mount_tag=out \
  -device isa-debug-exit,iobase=0x501,iosize=2
qemu_rc=$?
set -e

cat "$out/log" 2>/dev/null || true
if [ ! -f "$out/rc" ]; then
  echo "run-vm-test: the VM did not run the test (qemu exit $qemu_rc); console:" >&2
  tail -40 "$out/console.log" >&2 || true
  exit 1
fi
rc=$(cat "$out/rc")
expected=$(( ((0x50 + (rc > 100 ? 100 : rc)) << 1) | 1 ))
if [ "$qemu_rc" -ne "$expected" ]; then
  echo "run-vm-test: qemu exit $qemu_rc, expected $expected for test exit $rc" >&2
  tail -20 "$out/console.log" >&2 || true
fi
exit "$rc"
