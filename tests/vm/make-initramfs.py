#!/usr/bin/python3
"""Writes a gzip-compressed initramfs (cpio "newc" format) from a list of entries.

Usage: make-initramfs.py OUT.cpio.gz ENTRY...
  ENTRY is  dir:PATH  |  file:PATH=HOSTFILE[:MODE]  |  link:PATH=TARGET
There is no cpio program on the build machine; the format is simple enough to write
directly (see the kernel's Documentation/driver-api/early-userspace/buffer-format.rst).
"""
import gzip
import os
import sys


def header(ino, mode, size, nlink, name):
    fields = [ino, mode, 0, 0, nlink, 0, size, 0, 0, 0, 0, len(name) + 1, 0]
    h = b"070701" + b"".join(b"%08X" % f for f in fields)
    data = h + name.encode() + b"\0"
    return data + b"\0" * ((4 - len(data) % 4) % 4)


def main():
    out, entries = sys.argv[1], sys.argv[2:]
    blob = bytearray()
    ino = 1
    for e in entries:
        kind, _, spec = e.partition(":")
        if kind == "dir":
            blob += header(ino, 0o040755, 0, 2, spec.lstrip("/"))
        elif kind == "file":
            path, _, src = spec.partition("=")
            mode = 0o100644
            if src.count(":") == 1 and src.rsplit(":", 1)[1].isdigit():
                src, m = src.rsplit(":", 1)
                mode = 0o100000 | int(m, 8)
            with open(src, "rb") as f:
                data = f.read()
            blob += header(ino, mode, len(data), 1, path.lstrip("/"))
            blob += data + b"\0" * ((4 - len(data) % 4) % 4)
        elif kind == "link":
            path, _, target = spec.partition("=")
            t = target.encode()
            blob += header(ino, 0o120777, len(t), 1, path.lstrip("/"))
            blob += t + b"\0" * ((4 - len(t) % 4) % 4)
        else:
            sys.exit("make-initramfs: bad entry " + e)
        ino += 1
    blob += header(ino, 0, 0, 1, "TRAILER!!!")
    with gzip.open(out, "wb", compresslevel=1) as f:
        f.write(bytes(blob))


if __name__ == "__main__":
    main()
