#!/usr/bin/env bash
# The bash completion of maglev, from the commands' own --help (so it cannot drift from them):
# the subcommands after `maglev` (and after `maglev fit` / `maglev batch`), each command's
# options after it, and file names for an option's value and for positional arguments.
# Usage: make_completion.sh <maglev binary> > maglev  (installed to share/bash-completion/completions)
set -euo pipefail
maglev=$1

subcommands() { local help; help=$("$maglev" "$@" --help); awk '/^Subcommands:/ {s = 1; next} s && /^  [a-z]/ {print $1}' <<< "$help"; }
options() {
  local help; help=$("$maglev" "$@" --help)
  grep -oE '^ {2}(-[A-Za-z],)?--[A-Za-z0-9][A-Za-z0-9-]*' <<< "$help" | sed -E 's/^ +//; s/,/ /' | tr '\n' ' '
}

cat <<'HEAD'
# bash completion for maglev (generated from `maglev <command> --help` by cmake/make_completion.sh)
_maglev() {
  local cur prev words cword
  _init_completion 2> /dev/null || {
    cur=${COMP_WORDS[COMP_CWORD]}; prev=${COMP_WORDS[COMP_CWORD-1]}; words=("${COMP_WORDS[@]}"); cword=$COMP_CWORD
  }
  # The command path: the words before the cursor that are not options.
  local path="" i
  for ((i = 1; i < cword; i++)); do
    case ${words[i]} in -*) break ;; *) path="$path ${words[i]}" ;; esac
  done
  path=${path# }
  local commands="" options=""  # what may come next: subcommand names, options
  case $path in
HEAD
top=$(subcommands)
printf '    "") commands="%s"; options="--help --version" ;;\n' "$(tr '\n' ' ' <<< "$top" | sed 's/ $//')"
for cmd in $top; do
  subs=$(subcommands "$cmd")
  if [ -n "$subs" ]; then
    printf '    "%s") commands="%s"; options="%s" ;;\n' "$cmd" "$(tr '\n' ' ' <<< "$subs" | sed 's/ $//')" "$(options "$cmd" | sed 's/ $//')"
    for sub in $subs; do
      printf '    "%s %s"*) options="%s" ;;\n' "$cmd" "$sub" "$(options "$cmd" "$sub" | sed 's/ $//')"
    done
  else
    printf '    "%s"*) options="%s" ;;\n' "$cmd" "$(options "$cmd" | sed 's/ $//')"
  fi
done
cat <<'TAIL'
  esac
  if [[ $cur == -* ]]; then
    COMPREPLY=($(compgen -W "$options" -- "$cur"))
  elif [[ -n $commands && $prev != -* ]]; then
    COMPREPLY=($(compgen -W "$commands" -- "$cur"))
  else
    COMPREPLY=($(compgen -f -- "$cur"))  # an option's value or a positional: most are files
  fi
}
complete -o filenames -F _maglev maglev
TAIL
