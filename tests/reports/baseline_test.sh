#!/usr/bin/env bash
# Regression test of one bundled dataset: recompute its results with the current build
# (reports/baselines/pipelines.sh) and compare them with the stored baseline; maglev report
# exits 1 on a regression, printing the verdict table.
#   baseline_test.sh MAGLEV DATASET
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
baseline="$root/reports/baselines/$2.json"
if [ -n "${MAGLEV_SANITIZED:-}" ]; then
  # Under ASan/UBSan (scripts/test.sh --sanitize) the profile likelihoods of all ten ring
  # parameters would take most of the sanitized suite's time: profile two (a well and a poorly
  # determined one), and compare against the baseline without the other profiles' quantities.
  # Every job still runs, through every code path, under the sanitizers.
  export MAGLEV_PIPELINE_PROFILE=R1,beta
  python3 - "$baseline" "$work/baseline.json" <<'EOF'
import json, sys
base = json.load(open(sys.argv[1]))
kept = ("identify:profile.R1.", "identify:profile.beta.")
base["quantities"] = [q for q in base["quantities"]
                      if not q["key"].startswith("identify:profile.") or q["key"].startswith(kept)]
json.dump(base, open(sys.argv[2], "w"), indent=1)
EOF
  baseline="$work/baseline.json"
fi
mapfile -t results < <(bash "$root/reports/baselines/pipelines.sh" "$1" "$2" "$work")
[ ${#results[@]} -gt 0 ] || { echo "no results for $2" >&2; exit 1; }
"$1" report --no-progress --results "${results[@]}" --out "$work/report.html" --baseline "$baseline"
