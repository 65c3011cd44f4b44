#!/usr/bin/env bash
# Prepares, once, what the V4L2 VM test boots (notes.md, "V4L2: the kernel's vivid driver
# in a qemu VM"): Debian's kernel package (fetched with `apt-get download`, unpacked with
# `dpkg -x`), the uncompressed kernel extracted from its bzImage, and an initramfs with
# busybox, the modules vivid and 9p need (dependencies resolved from modules.dep) and
# tests/vm/init. Everything goes into CACHE_DIR; a second run reuses it.
#
# Usage: prepare-vm.sh CACHE_DIR        exit 77 when something needed is missing (skip)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
cache="${1:?usage: prepare-vm.sh CACHE_DIR}"
mkdir -p "$cache"
cd "$cache"

skip() { echo "prepare-vm: $*" >&2; exit 77; }
command -v qemu-system-x86_64 >/dev/null || skip "qemu-system-x86_64 missing (package qemu-system-x86)"
[ -x /bin/busybox ] || skip "/bin/busybox missing (package busybox-static)"
file -L /bin/busybox 2>/dev/null | grep -q "statically linked" || skip "/bin/busybox is not static (busybox-static)"

# 1. The kernel package: the version linux-image-amd64 points at, or one already here.
if [ ! -f kernel.ok ]; then
  deb=$(ls linux-image-6.1.0-*-amd64*.deb 2>/dev/null | head -1 || true)
  if [ -z "$deb" ]; then
    pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-6/ {print $2; exit}')
    [ -n "$pkg" ] || pkg=$(apt-cache search --names-only '^linux-image-6\.1\.0-[0-9]+-amd64$' | awk '{print $1}' | sort -V | tail -1)
    [ -n "$pkg" ] || skip "no linux-image-6.1.0-*-amd64 package known to apt"
    echo "prepare-vm: apt-get download $pkg" >&2
    apt-get download "$pkg" >&2 || skip "apt-get download $pkg failed (no network?)"
    deb=$(ls linux-image-6.1.0-*-amd64*.deb | head -1)
  fi
  rm -rf root
  dpkg -x "$deb" root
  touch kernel.ok
fi
kver=$(ls root/lib/modules | head -1)
moddir="root/lib/modules/$kver"

# 2. vmlinux: the compressed payload inside the bzImage, found by its magic number.
if [ ! -s vmlinux ]; then
  bz="root/boot/vmlinuz-$kver"
  for magic in 'FD377A585A00:xz -dc' '1F8B0800:gzip -dc' '28B52FFD:zstd -dc' '02214C18:lz4 -dc'; do
    hex=${magic%%:*}
    tool=${magic#*:}
    off=$(od -An -v -tx1 "$bz" | tr -d ' \n' | grep -ob "$(echo "$hex" | tr 'A-F' 'a-f')" | head -1 | cut -d: -f1 || true)
    [ -n "$off" ] || continue
    tail -c +$((off / 2 + 1)) "$bz" | $tool > vmlinux.tmp 2>/dev/null || true
    if [ "$(head -c 4 vmlinux.tmp | od -An -tx1 | tr -d ' ')" = "7f454c46" ]; then
      mv vmlinux.tmp vmlinux
      break
    fi
  done
  rm -f vmlinux.tmp
  [ -s vmlinux ] || skip "could not extract vmlinux from $bz"
fi

# 3.-4. (skipped when the initramfs is newer than everything it is made of)
if [ -s initramfs.cpio.gz ] && [ initramfs.cpio.gz -nt "$here/init" ] && [ initramfs.cpio.gz -nt "$here/prepare-vm.sh" ] \
   && [ initramfs.cpio.gz -nt kernel.ok ]; then
  exit 0
fi

# 3. Modules in load order (each after its dependencies), decompressed. The package has
# no modules.dep (depmod writes it at install time) and this machine has no depmod: the
# dependencies come from each module's own "depends=" field.
want="virtio_pci 9pnet_virtio 9p vivid overlay"
rm -rf mods && mkdir -p mods
find "$moddir/kernel" -name '*.ko*' > mods/index
path_of() {  # module name -> file ('-' and '_' are the same in module names)
  local n=${1//-/_}
  awk -v n="$n" '{ b=$0; sub(/.*\//, "", b); sub(/\.ko.*/, "", b); gsub(/-/, "_", b); if (b == n) { print; exit } }' mods/index
}
modinfo_of() {
  case "$1" in
    *.xz) xz -dc "$1" ;;
    *.zst) zstd -qdc "$1" ;;
    *) cat "$1" ;;
  esac
}
order=()
resolve() {
  local path d
  path=$(path_of "$1")
  [ -n "$path" ] || return 0   # built into the kernel
  for p in "${order[@]:-}"; do [ "$p" = "$path" ] && return 0; done
  for d in $(modinfo_of "$path" | tr '\0' '\n' | sed -n 's/^depends=//p' | tr ',' ' '); do
    resolve "$d"
  done
  for p in "${order[@]:-}"; do [ "$p" = "$path" ] && return 0; done
  order+=("$path")
}
for m in $want; do resolve "$m"; done
: > mods/list
for p in "${order[@]}"; do
  b=$(basename "$p")
  case "$b" in
    *.ko.xz) b=${b%.xz} ;;
    *.ko.zst) b=${b%.zst} ;;
  esac
  modinfo_of "$p" > "mods/$b"
  echo "$b" >> mods/list
done
grep -q '^vivid.ko$' mods/list || skip "vivid.ko not in $deb"

# 4. The initramfs.
entries=(dir:bin dir:dev dir:proc dir:sys dir:host dir:out dir:mods dir:scratch
         file:bin/busybox=/bin/busybox:755 link:bin/sh=busybox
         file:init="$here/init":755 file:mods/list=mods/list)
for b in $(cat mods/list); do entries+=("file:mods/$b=mods/$b"); done
/usr/bin/python3 "$here/make-initramfs.py" initramfs.cpio.gz "${entries[@]}"
echo "$kver" > kernel-version
echo "prepare-vm: kernel $kver, modules: $(tr '\n' ' ' < mods/list)" >&2
