#!/usr/bin/env bash
# The fleet report on 1 000 results files (issue target: under 10 s): 100 rigs x 10 runs, made
# from one identify result (bench/fleet/make_fleet.py jitters each parameter by its own sigma
# and makes rig-007 drift), then `maglev report --fleet` timed as a whole process, best of 3.
# Usage: bash bench/fleet/run.sh [path/to/maglev]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
maglev="${1:-$root/build/cli/maglev}"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
"$maglev" simulate --model "$root/datasets/thomson_ring/traces/truth.toml" --duration 0.3 \
  --noise i1=0.05,z=0.001 --z-rate 120 --channels v,i1,z --out "$dir/t.csv" > /dev/null
"$maglev" identify --model "$root/datasets/thomson_ring/traces/truth.toml" --trace "$dir/t.csv" \
  --free R1,l1,beta --starts 1 --noise i1=0.05,z=0.001 --json "$dir/seed.json" > /dev/null
/usr/bin/python3 "$root/bench/fleet/make_fleet.py" "$dir/seed.json" "$dir/fleet" 100 10
best=""
for k in 1 2 3; do
  start=$(date +%s.%N)
  set +e
  "$maglev" report --fleet --no-progress --results "$dir"/fleet/*/*/identify.json --out "$dir/fleet.html" > "$dir/out.txt" 2>&1
  status=$?
  set -e
  end=$(date +%s.%N)
  t=$(echo "$end - $start" | bc)
  echo "run $k: $t s (exit $status: $(grep -c '^DRIFT' "$dir/out.txt") drifted parameters)"
  if [ -z "$best" ] || [ "$(echo "$t < $best" | bc)" = 1 ]; then best=$t; fi
done
echo "fleet report, 1000 results files: best of 3 $best s (target < 10 s)"
