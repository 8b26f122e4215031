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
# The Python module stands beside the command line: it calls the libraries, never cli/.
if hits=$(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"cli/' "$root/python" --include='*.h' --include='*.cc' 2>/dev/null); then
  echo "back-edge: python/ includes cli/:"
  echo "${hits//$root\//}"
  status=1
fi
[ $status -eq 0 ] && echo "one-way chain holds: ${layers[*]}"
exit $status
