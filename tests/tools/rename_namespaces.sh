#!/bin/sh
# Brings C++ sources to the project's namespace scheme (docs/architecture.md, "Names"):
#   fslab            the core, every library of core/ (no per-library namespaces)
#   fslab::ui        the Qt layer (ui/, app/gui)
#   fslab::cli       the command line (app/cli)
#   fslab::testing   every test helper (tests/)
#   fslab::fuzz      the fuzz harnesses' helpers
# and to the file names it renamed. It folds the old library namespaces fslab::capture,
# fslab::calib and fslab::synth into fslab and the old helper namespaces (fslab::test,
# fslab::capture::testing, fslab::calib::test, fslab::ui::testing) into fslab::testing.
# Idempotent: run it over a tree (default: the repository) after merging older code.
#
#   tests/tools/rename_namespaces.sh [DIR...]
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
[ $# -gt 0 ] || set -- "$root/core" "$root/ui" "$root/app" "$root/tests" "$root/docs" "$root/README.md"

# core/capture/background.* held detached jobs; core/objects/background.* is the
# background model. Only the second keeps the name.
if [ -f "$root/core/capture/background.h" ]; then
  git -C "$root" mv core/capture/background.h core/capture/detached_jobs.h
  git -C "$root" mv core/capture/background.cpp core/capture/detached_jobs.cpp
fi

find "$@" -type f \( -name '*.h' -o -name '*.cpp' -o -name '*.md' -o -name 'CMakeLists.txt' \) \
    -not -path '*/build*' -print0 |
  xargs -0 python3 -c '
import re, sys
subs = [
    # helper namespaces first (they contain the library names)
    (r"\bfslab::(?:capture|calib|ui)::test(?:ing)?\b", "fslab::testing"),
    (r"\bfslab::test\b(?!ing)", "fslab::testing"),
    (r"(?<![\w:])(?:capture|calib)::test(?:ing)?::", "testing::"),
    (r"(?<![\w:])test::(?=[A-Za-z_])", "testing::"),
    # the calibration board detector options share their old name with the pose library
    # marker detector options
    (r"\b(?:fslab::)?calib::DetectOptions\b", "BoardDetectOptions"),
    # library namespaces
    (r"\bnamespace fslab::(?:capture|calib|synth)\b", "namespace fslab"),
    (r"\bfslab::(?:capture|calib|synth)::", "fslab::"),
    (r"(?<![\w:./])(?:capture|calib|synth)::(?=[A-Za-z_])", ""),
    # file names
    (r"core/capture/background\.(h|cpp)\b", r"core/capture/detached_jobs.\1"),
    (r"(?<![\w/])capture/background\.(h|cpp)\b", r"capture/detached_jobs.\1"),
]
calib_only = [(r"(?<![\w:])DetectOptions\b", "BoardDetectOptions")]
capture_cmake = [(r"\bbackground\.cpp\b", "detached_jobs.cpp")]
for path in sys.argv[1:]:
    with open(path, encoding="utf-8") as f:
        text = f.read()
    new = text
    extra = capture_cmake if path.endswith("core/capture/CMakeLists.txt") else []
    if "/core/calib/" in path or "/tests/core/calib/" in path:
        extra = calib_only + extra
    for pattern, repl in subs + extra:
        if path.endswith(".md") and pattern.startswith("(?<![\\w:])test::"):
            continue
        new = re.sub(pattern, repl, new)
    if new != text:
        with open(path, "w", encoding="utf-8") as f:
            f.write(new)
        print("renamed in", path)
'
