#!/usr/bin/env bash
# The generated bash completion (cmake/make_completion.sh) completes maglev's commands, each
# command's options and file names, as `maglev --help` and `maglev <command> --help` list them.
# Usage: completion_test.sh <build dir> <maglev binary>
set -euo pipefail
build=$1 maglev=$2
# shellcheck disable=SC1091
source "$build/completion/maglev"
complete_words() {  # the completions of the last word of "$@"
  COMP_WORDS=("$@"); COMP_CWORD=$(( $# - 1 )); COMPREPLY=()
  _maglev
  echo "${COMPREPLY[*]}"
}
failures=0
expect() {  # expect "<completions>" <words...>
  local want=$1; shift
  local got; got=$(complete_words "$@")
  if [ "$got" != "$want" ]; then echo "completion of '$*': got '$got', expected '$want'" >&2; failures=$((failures + 1)); fi
}
# Every subcommand of `maglev --help`, in its order.
commands=$("$maglev" --help | awk '/^Subcommands:/ {s = 1; next} s && /^  [a-z]/ {print $1}' | tr '\n' ' ')
expect "${commands% }" maglev ""
expect "simulate" maglev sim
expect "--model" maglev simulate --mo
expect "exponential semi-empirical inductance-gap" maglev fit ""
expect "--curve" maglev fit exponential --cu
expect "--slurm" maglev batch plan --sl
# An option's value: file names.
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
touch "$dir/model_a.toml"
expect "$dir/model_a.toml" maglev identify --model "$dir/model_a"
# Every option of identify's --help is offered after `maglev identify --`.
want=$("$maglev" identify --help | grep -oE '^ {2}(-[A-Za-z],)?--[A-Za-z0-9][A-Za-z0-9-]*' | grep -oE -- '--[A-Za-z0-9-]+' | sort | tr '\n' ' ')
got=$(complete_words maglev identify -- | tr ' ' '\n' | grep -- '^--' | sort | tr '\n' ' ')
[ "$got" = "$want" ] || { echo "identify's options: got '$got', expected '$want'" >&2; failures=$((failures + 1)); }
[ "$failures" -eq 0 ] || exit 1
echo "completion_test: OK"
