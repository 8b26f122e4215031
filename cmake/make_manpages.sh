#!/usr/bin/env bash
# One man page per command from its --help (help2man): maglev.1, and maglev-<command>.1 for every
# subcommand; a command with subcommands of its own (fit, batch) has their help in its page.
# Usage: make_manpages.sh <maglev binary> <output folder> <version>
set -euo pipefail
maglev=$1 out=$2 version=$3
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The subcommands named in a --help text: the first word of each line of its "Subcommands:" block.
# (The help is read whole first: a reader that stops early must not cut the writer off.)
subcommands() { local help; help=$("$maglev" "$@" --help); awk '/^Subcommands:/ {s = 1; next} s && /^  [a-z]/ {print $1}' <<< "$help"; }
# The one-line description of a subcommand: its --help's first line, without a final period.
synopsis() { local help; help=$("$maglev" "$@" --help); sed -n -e '1{s/[.:]$//' -e 's/ (.*$//' -e p -e '}' <<< "$help"; }

page() {  # page <name> <words of the command...>
  local name=$1; shift
  local wrapper=$work/$name
  {
    echo '#!/bin/sh'
    echo 'if [ "$1" = --version ]; then echo "maglev '"$version"'"; exit 0; fi'
    printf '"%s"' "$maglev"; printf ' %s' "$@"; echo ' --help'
    # The subcommands' own help, for a command with subcommands (the top level has a page each).
    [ $# -eq 0 ] || for sub in $(subcommands "$@"); do
      echo "echo; echo 'maglev $* $sub:'"
      printf '"%s"' "$maglev"; printf ' %s' "$@" "$sub"; echo ' --help | sed "s/^/  /"'
    done
  } > "$wrapper"
  chmod +x "$wrapper"
  local description
  if [ $# -eq 0 ]; then
    description="identify magnetic-levitation rigs from lab data and design their controllers"
  else
    description=$(synopsis "$@")
  fi
  help2man --no-info --no-discard-stderr --section 1 --source "maglev $version" \
    --manual "maglev manual" --name "$description" --output "$out/$name.1" "$wrapper"
  # The wrapper's path is what help2man saw as the program: name the command instead.
  sed -i "s|$work/||g" "$out/$name.1"
  gzip -n -9 -f "$out/$name.1"
}

page maglev
for cmd in $(subcommands); do
  page "maglev-$cmd" "$cmd"
done
