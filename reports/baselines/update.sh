#!/usr/bin/env bash
# Regenerates the stored baselines of this folder from the current build:
#   bash reports/baselines/update.sh [MAGLEV]     (default build/cli/maglev)
# Run it only when a change of results is intended, and say why in the commit.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
maglev="${1:-$here/../../build/cli/maglev}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for dataset in $("$here/pipelines.sh" --list); do
  mapfile -t results < <("$here/pipelines.sh" "$maglev" "$dataset" "$work/$dataset")
  "$maglev" report --no-progress --results "${results[@]}" --out "$work/$dataset/report.html" \
    --title "maglev baseline: $dataset" --write-baseline "$here/$dataset.json" > /dev/null
  echo "baseline written: $here/$dataset.json"
done
