#!/usr/bin/env bash
# The one-way chain of docs/architecture.md: core (src/) → identify/ → design/ → reports/ →
# cli/. Fails, naming the file and line, for an #include of a folder above the file's own.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
layers=(src identify design reports cli)
status=0
for ((k = 0; k < ${#layers[@]}; ++k)); do
  above=("${layers[@]:k+1}")
  [ ${#above[@]} -eq 0 ] && continue
  pattern="^[[:space:]]*#[[:space:]]*include[[:space:]]*\"($(IFS='|'; echo "${above[*]}"))/"
  if hits=$(grep -rnE "$pattern" "$root/${layers[k]}" --include='*.h' --include='*.cc'); then
    echo "back-edge: a file under ${layers[k]}/ includes a folder above it:"
    echo "${hits//$root\//}"
    status=1
  fi
done
[ $status -eq 0 ] && echo "one-way chain holds: ${layers[*]}"
exit $status
