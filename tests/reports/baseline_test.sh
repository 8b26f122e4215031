#!/usr/bin/env bash
# Regression test of one bundled dataset: recompute its results with the current build
# (reports/baselines/pipelines.sh) and compare them with the stored baseline; maglev report
# exits 1 on a regression, printing the verdict table.
#   baseline_test.sh MAGLEV DATASET
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mapfile -t results < <(bash "$root/reports/baselines/pipelines.sh" "$1" "$2" "$work")
[ ${#results[@]} -gt 0 ] || { echo "no results for $2" >&2; exit 1; }
"$1" report --no-progress --results "${results[@]}" --out "$work/report.html" \
  --baseline "$root/reports/baselines/$2.json"
