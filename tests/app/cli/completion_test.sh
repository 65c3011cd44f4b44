#!/usr/bin/env bash
# The bash completion (resources/completion/fslab-cli) against the built fslab-cli: the
# subcommands, a subcommand's options and an option's listed choices come from the
# program's own help; other values complete as file names.
#   completion_test.sh SOURCE_DIR CLI
set -uo pipefail
src=$1 cli=$2
PATH="$(dirname "$cli"):$PATH"
# shellcheck source=/dev/null
source "$src/resources/completion/fslab-cli"
cd "$src"
failures=0
expect() {  # expect "WANTED" WORDS...: the completion of the last word is WANTED
  local want=$1; shift
  COMP_WORDS=("$@"); COMP_CWORD=$((${#COMP_WORDS[@]} - 1)); COMPREPLY=()
  _fslab_cli
  local got="${COMPREPLY[*]}"
  if [ "$got" = "$want" ]; then echo "ok    ${COMP_WORDS[*]} -> $got"
  else echo "FAIL  ${COMP_WORDS[*]} -> '$got', expected '$want'"; failures=$((failures + 1)); fi
}
subs=$(fslab-cli --help | sed -n '/^Subcommands:/,$p' | tail -n +2 | awk 'NF {print $1}' | tr '\n' ' ')
expect "${subs}--help --version" fslab-cli ""
expect "floor" fslab-cli fl
expect "--rig --right --rig-out" fslab-cli floor --ri
expect "--max-rms-px" fslab-cli floor --max
expect "road road-background" fslab-cli synth --scene r
expect "kannala_brandt" fslab-cli calibrate --model ka
expect "README.md" fslab-cli floor --rig READ
expect "--help" fslab-cli --he
# Every option of every subcommand completes from its first letters.
for sub in $subs; do
  for opt in $(fslab-cli "$sub" --help | grep -oE '^ +(-[a-zA-Z],)?--[a-zA-Z0-9-]+' | sed -E 's/^ +(-[a-zA-Z],)?//'); do
    COMP_WORDS=(fslab-cli "$sub" "$opt"); COMP_CWORD=2; COMPREPLY=(); _fslab_cli
    [[ " ${COMPREPLY[*]} " == *" $opt "* ]] || { echo "FAIL  fslab-cli $sub $opt does not complete to itself"; failures=$((failures + 1)); }
  done
done
echo "completion_test: $failures failures"
[ "$failures" -eq 0 ]
