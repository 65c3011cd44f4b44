#!/usr/bin/env bash
# Renders the icon's PNGs (48, 128, 256 px) from the SVG beside this script, with
# rsvg-convert (librsvg2-bin, in installers/install-deps.sh). Run again after editing the
# SVG and commit the PNGs: the build uses them as they are and does not need rsvg-convert.
set -euo pipefail
cd "$(dirname "$0")"
for size in 48 128 256; do
  rsvg-convert -w "$size" -h "$size" io.github.fslab.Fslab.svg -o "io.github.fslab.Fslab-$size.png"
done
