#!/usr/bin/env bash
# Writes a program's man page from its own --help and --version (help2man), so that the
# page says what the program does: `make_man.sh BINARY NAME OUT.1.gz`.
#   fslab-cli: the top-level help, then each subcommand's help (SUBCOMMANDS), the exit
#              status and where the file formats are described.
#   fslab:     the app's options.
# Run from the build (cmake/Packaging.cmake); the page is gzipped without a timestamp.
set -euo pipefail
bin=$1 name=$2 out=$3
dir=$(cd "$(dirname "$bin")" && pwd)
prog=$(basename "$bin")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export QT_QPA_PLATFORM=offscreen  # the app prints its help without a display
export LC_ALL=C.UTF-8          # the help texts hold UTF-8 (—, °)
# The program found on PATH, so that its usage lines say "fslab-cli", not the build path.
export PATH="$dir:$PATH"

{
  if [ "$prog" = fslab-cli ]; then
    echo "[SUBCOMMANDS]"
    "$prog" --help | sed -n '/^Subcommands:/,$p' | tail -n +2 | awk '{print $1}' | while read -r sub; do
      [ -n "$sub" ] || continue
      echo ".SS $prog $sub"
      echo ".nf"
      "$prog" "$sub" --help | sed -e 's/\\/\\e/g' -e 's/^\./\\\&./'
      echo ".fi"
    done
    cat <<'TXT'
[EXIT STATUS]
0 on success (a result with warnings is still 0: the report's "warnings" array holds
them); 2 for bad arguments or bad input (the message names the file and the problem);
1 for any other failure (a camera lost during a recording, an output that could not be
written). Outputs are written only when the whole run succeeds.
TXT
  fi
  cat <<'TXT'
[SEE ALSO]
The file formats and the command line's contract: /usr/share/doc/fslab/docs/formats.md;
the user guide: /usr/share/doc/fslab/docs/user-guide.md.
TXT
} > "$work/include.h2m"

help2man --no-info --locale C.UTF-8 --section 1 --name "$name" --include "$work/include.h2m" --output "$work/$prog.1" "$prog"
gzip -9 -n -c "$work/$prog.1" > "$out"
