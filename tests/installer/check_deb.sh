#!/usr/bin/env bash
# Builds the .deb from a build folder with cpack, into a temporary folder, and checks it:
# the binaries, the desktop entry, the icons, the AppStream metadata and the docs are in
# it where they belong; its control fields (name, version, maintainer, description, a
# Depends line naming Qt 5, VTK, OpenCV, Aravis and yaml-cpp); the desktop entry and the
# metadata validate; and fslab-cli and fslab run from the extracted tree.
#
#   check_deb.sh BUILD_DIR SOURCE_DIR VERSION CPACK
set -euo pipefail
build=$1 src=$2 version=$3 cpack=$4
id=io.github.fslab.Fslab

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
check() {  # check DESCRIPTION COMMAND...: runs the command, counts a failure
  local what=$1; shift
  if "$@" >"$tmp/check.out" 2>&1; then
    echo "ok    $what"
  else
    echo "FAIL  $what"; sed 's/^/      /' "$tmp/check.out"; failures=$((failures + 1))
  fi
}
has_line() { grep -qxF -- "$1" "$2"; }

# Build the package (cpack runs the install rules into its own staging folder below -B).
if ! (cd "$build" && "$cpack" -G DEB -B "$tmp/out" --config CPackConfig.cmake) >"$tmp/cpack.log" 2>&1; then
  cat "$tmp/cpack.log"; echo "FAIL  cpack -G DEB"; exit 1
fi
arch=$(dpkg --print-architecture)
deb=$tmp/out/fslab_${version}_${arch}.deb
check "cpack wrote fslab_${version}_${arch}.deb" test -f "$deb"
[ -f "$deb" ] || exit 1
echo "      $(du -h "$deb" | cut -f1) $(basename "$deb")"

# Contents: `dpkg-deb -c` lists "mode owner size date time ./path".
dpkg-deb -c "$deb" >"$tmp/contents"
awk '{print $6}' "$tmp/contents" | sed 's|^\./|/|' >"$tmp/files"
# The core's dev files (headers, static libraries, CMake and pkg-config files) are not
# the app's: `cmake --install --component dev` (check_dev.sh).
check "no core headers or static libraries in the app's package" \
  bash -c "! grep -E '^/usr/include/|\\.a\$|/cmake/fslab/|/pkgconfig/fslab\\.pc\$' '$tmp/files'"
for f in /usr/bin/fslab /usr/bin/fslab-cli; do
  check "$f is there and executable" grep -qE "^-rwxr-xr-x .* \.$f\$" "$tmp/contents"
done
check "desktop entry" has_line /usr/share/applications/$id.desktop "$tmp/files"
check "scalable icon" has_line /usr/share/icons/hicolor/scalable/apps/$id.svg "$tmp/files"
for s in 48 128 256; do
  check "${s}x$s icon" has_line /usr/share/icons/hicolor/${s}x$s/apps/$id.png "$tmp/files"
done
check "AppStream metainfo" has_line /usr/share/metainfo/$id.metainfo.xml "$tmp/files"
check "README" has_line /usr/share/doc/fslab/README.md "$tmp/files"
check "LICENSE" has_line /usr/share/doc/fslab/LICENSE "$tmp/files"
check "Debian copyright file" has_line /usr/share/doc/fslab/copyright "$tmp/files"
for md in "$src"/docs/*.md; do
  check "docs/$(basename "$md")" has_line "/usr/share/doc/fslab/docs/$(basename "$md")" "$tmp/files"
done
owned_by_root() { ! awk '$2 != "root/root"' "$tmp/contents" | grep -q .; }
check "every file owned by root/root" owned_by_root

# Control fields.
field() { dpkg-deb -f "$deb" "$1"; }
dpkg-deb -I "$deb" >"$tmp/info"
check "Package: fslab" test "$(field Package)" = fslab
check "Version: $version (project VERSION)" test "$(field Version)" = "$version"
check "Architecture: $arch" test "$(field Architecture)" = "$arch"
check "Section: science" test "$(field Section)" = science
check "Maintainer set" grep -qE '^ Maintainer: .+<.+@.+>' "$tmp/info"
description_ok() {  # a summary line, then a long text of two lines or more that does not repeat it
  field Description >"$tmp/description"
  local summary second
  summary=$(head -1 "$tmp/description"); second=$(sed -n '2s/^ *//p' "$tmp/description")
  [ -n "$summary" ] && [ "$second" != "$summary" ] && [ "$(wc -l <"$tmp/description")" -ge 3 ]
}
check "Description: a summary and a long text" description_ok
field Depends | tr ',' '\n' | sed 's/^ *//' >"$tmp/depends"
echo "      Depends: $(field Depends | cut -c1-200)..."
for lib in libqt5widgets5 libqt5gui5 libqt5core5a libvtk9 libopencv-core libopencv-calib3d \
           libaravis-0.8-0 libyaml-cpp0.7 libstdc++6; do
  check "Depends names $lib" grep -q "^$lib" "$tmp/depends"
done

# Extracted tree: the files validate and the binaries run.
x=$tmp/root
dpkg-deb -x "$deb" "$x"
check "desktop-file-validate" desktop-file-validate "$x/usr/share/applications/$id.desktop"
check "desktop entry: Exec=fslab %F, Icon=$id, Categories Science;Engineering;" bash -c "
  grep -qx 'Exec=fslab %F' '$x/usr/share/applications/$id.desktop' &&
  grep -qx 'Icon=$id' '$x/usr/share/applications/$id.desktop' &&
  grep -qx 'Categories=Science;Engineering;' '$x/usr/share/applications/$id.desktop'"
check "appstreamcli validate --no-net" appstreamcli validate --no-net "$x/usr/share/metainfo/$id.metainfo.xml"
check "metainfo: release $version, launchable $id.desktop" bash -c "
  grep -qF '<release version=\"$version\"' '$x/usr/share/metainfo/$id.metainfo.xml' &&
  grep -qF '>$id.desktop</launchable>' '$x/usr/share/metainfo/$id.metainfo.xml'"
check "metainfo: project_license Apache-2.0" \
  grep -qF '<project_license>Apache-2.0</project_license>' "$x/usr/share/metainfo/$id.metainfo.xml"
check "copyright file: DEP-5, Apache-2.0" bash -c "
  head -1 '$x/usr/share/doc/fslab/copyright' | grep -qF 'copyright-format/1.0' &&
  grep -qx 'License: Apache-2.0' '$x/usr/share/doc/fslab/copyright'"
check "LICENSE is the Apache License 2.0" grep -qF 'Version 2.0, January 2004' "$x/usr/share/doc/fslab/LICENSE"
check "scalable icon is SVG" bash -c "file -b '$x/usr/share/icons/hicolor/scalable/apps/$id.svg' | grep -q SVG"
for s in 48 128 256; do
  check "${s}x$s icon is a $s x $s PNG" bash -c \
    "file -b '$x/usr/share/icons/hicolor/${s}x$s/apps/$id.png' | grep -q 'PNG image data, $s x $s'"
done
for b in fslab fslab-cli; do
  check "$b has no RUNPATH into the build folder" bash -c \
    "! readelf -d '$x/usr/bin/$b' | grep -E 'R(UN)?PATH' | grep -qF '$build'"
  check "$b is stripped" bash -c "file -b '$x/usr/bin/$b' | grep -q ', stripped'"
done
check "fslab-cli --version prints $version" bash -c "'$x/usr/bin/fslab-cli' --version | grep -qF '$version'"
check "fslab-cli --version names the licence" bash -c "'$x/usr/bin/fslab-cli' --version | grep -qF 'Apache-2.0'"
check "fslab --version names the licence (offscreen)" bash -c \
  "QT_QPA_PLATFORM=offscreen '$x/usr/bin/fslab' --version | grep -qF 'Apache-2.0'"
check "fslab-cli --help exits 0" "$x/usr/bin/fslab-cli" --help
check "fslab --version prints $version (offscreen)" bash -c \
  "QT_QPA_PLATFORM=offscreen '$x/usr/bin/fslab' --version | grep -qF '$version'"

for b in fslab fslab-cli; do
  check "man page of $b" has_line /usr/share/man/man1/$b.1.gz "$tmp/files"
done
check "fslab-cli's man page holds every subcommand's help and the exit status" bash -c "
  page=\$(man -l '$x/usr/share/man/man1/fslab-cli.1.gz' 2>/dev/null)
  for sub in \$('$x/usr/bin/fslab-cli' --help | sed -n '/^Subcommands:/,\$p' | tail -n +2 | awk 'NF {print \$1}'); do
    grep -q \"^   fslab-cli \$sub\\\$\" <<< \"\$page\" || { echo \"no \$sub\"; exit 1; }
  done
  grep -q '^EXIT STATUS' <<< \"\$page\""
check "bash completion of fslab-cli" has_line /usr/share/bash-completion/completions/fslab-cli "$tmp/files"

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed"; exit 1
fi
echo "all checks passed"
